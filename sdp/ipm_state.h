// certigeo::sdp (internal) — iterate, directions and workspaces of the interior-point method.
// Everything is sized once in Allocate(); the iteration loop only writes into these buffers.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sdp/compiled_problem.h"
#include "sdp/cones.h"
#include "sdp/lanczos.h"

namespace certigeo::sdp::internal {

class ThreadTeam;  // sdp/thread_team.h

/// Per-block scaling data of the current iterate.
struct BlockScaling {
  Eigen::MatrixXd LX, LZ, Zinv;             // PSD: Cholesky factors, Z^-1
  // PSD blocks of order kBlasMinDim..kEigMinDim-1: L^-1 of each factor for the step-length
  // congruences, formed when MaxSteps first needs it in an iterate (LZ^-1 comes free with Z^-1).
  Eigen::MatrixXd LXinv, LZinv;
  bool lxinv_valid = false, lzinv_valid = false;
  Eigen::VectorXd h;                        // Nonnegative: x / z
  SocScaling soc;                           // SecondOrder: NT scaling
  Eigen::VectorXd u;                        // SecondOrder: W^-2 = (2 u u' - J) inv_eta2
  double inv_eta2 = 1.0;
  Eigen::VectorXd g;                        // SecondOrder: Schur scratch, B'u
  Eigen::MatrixXd work1, work2, work3;      // scratch
  SmallEigWorkspace small_eig;                          // step lengths, small blocks
  EigWorkspace eigws;                                   // step lengths, large blocks (LAPACK)
  LanczosWorkspace lanczos;                             // step lengths, order >= kLanczosMinDim
  // PSD blocks of order >= kLanczosMinDim whose coefficients touch few entries: the offsets
  // A(.) reads (sorted, unique), so H(Rz) and the corrector's G are formed only there, and the
  // corrector's dX in one fused product (SolveNewton, RecoverDirection).
  std::vector<int> pattern;
  bool sparse_pattern = false;
  bool g_fused = false;      // G holds only the pattern; dX = sigma_mu Zinv - X - sym((P + X dZ) Zinv)
  double g_sigma_mu = 0.0;
  Eigen::MatrixXd corr_pt;   // P' = (dXa dZa)' = dZa dXa of the corrector, when g_fused
  double step_lo_x = 0.0, step_lo_z = 0.0;  // MaxSteps: lower bounds of the block's steps
  Eigen::MatrixXd sub, tmp;                 // Schur scratch for vector cones
  Eigen::MatrixXd schur_u, schur_b, schur_s;  // PSD, factored_schur: AddPsdSchurFactored scratch
  // PSD, AddPsdSchur split over a thread team: two scratch matrices per helper thread (k x n
  // panels for the per-entry formula, n x n when a coef takes the dense path).
  std::vector<Eigen::MatrixXd> team_work;
  Eigen::VectorXd v1, v2, v3;               // SOC scratch
};

struct IpmState {
  Eigen::VectorXd y, dy, dy_aff;
  BlockMatrix X, Z, dX, dZ, dX_aff, dZ_aff, Rz, G, T;
  BlockMatrix HRz;             // H(Rz) of the current iterate (valid once hrz_valid)
  bool hrz_valid = false;
  std::vector<BlockScaling> scaling;

  Eigen::MatrixXd M;          // Schur complement (upper), factored in place
  Eigen::MatrixXd M_copy;     // unfactored upper triangle, for shifted retries
  Eigen::VectorXd rb;         // c - A(X)
  Eigen::VectorXd r1;         // right-hand side of the Schur system
  Eigen::VectorXd tmp_m;

  // Zero blocks: Bz (m x nz) maps the free X part into the equalities A(X) = c.
  Eigen::MatrixXd Bz, MtBz, K;
  Eigen::VectorXd r2, dxz, tmp_nz, dxz_corr;
  Eigen::VectorXd dy_corr;
  Eigen::VectorXd dy_before_cg;  // dy as the CG refinement found it, restored if CG made it worse
  // Extended-precision refinement (small blocks only): scratch of max block order squared.
  std::vector<long double> ld_dz, ld_t, ld_dx;
  std::vector<long double> ld_dy, ld_best, ld_r, ld_schur, ld_diag;
  std::vector<int> ld_live;  // PSD: indices of the columns of dz with a nonzero
  std::vector<int> ld_rows;  // PSD: indices of the nonzero rows of one column of dz
  bool ld_refine = false;     // every cone block is small enough and there are no Zero blocks
  double ld_floor = 0.0;      // absolute miss |A(dX) - rb| below which the fallback never runs
  int ld_schur_state = 0;     // long double Schur factor for this iterate: 0 none, 1 ok, -1 failed
  // Conjugate-gradient refinement of dy against the exact Schur operator.
  Eigen::VectorXd pcg_r, pcg_z, pcg_p, pcg_q, pcg_x;
  // Some block takes the factored Schur path or is of order >= kLanczosMinDim: applying the
  // operator costs dense products there, so the refinement runs only for misses above
  // ld_floor (see SolveNewton).
  bool costly_operator = false;
  BlockMatrix op_in, op_out;
  double rho = 1.0;
  std::vector<int> zero_offset;   // per block: first row in the stacked zero rows, or -1
  ThreadTeam* team = nullptr;     // helpers for the large kernels (owned by the Solver), or none

  void Allocate(const CompiledProblem& cp);
};

/// Computes scalings of (X, Z), forms and factors the Schur system.  False on failure.
bool FactorNewtonSystem(const CompiledProblem& cp, IpmState* s);

/// Solves the Newton system for the right-hand side G already in s->G (dX = G - H(dZ)):
/// writes dy, dX, dZ.  `dy`, `dX`, `dZ` may be the affine or the combined buffers.
void SolveNewton(const CompiledProblem& cp, IpmState* s, Eigen::VectorXd* dy, BlockMatrix* dX,
                 BlockMatrix* dZ);

/// Fills s->G for the predictor (sigma_mu = 0, no second-order term) or the corrector.
void FormComplementarityRhs(const CompiledProblem& cp, IpmState* s, double sigma_mu,
                            bool corrector);

/// Largest steps keeping X + a dX and Z + a dZ in the cones (capped at 1e30).  With cap > 0 a
/// PSD block whose X + cap dX (Z + cap dZ) has a Cholesky factor counts as allowing `cap`
/// without its eigenvalue being computed: callers that use min(1, gamma * step) only need to
/// know that the step is at least 1 / gamma.  Blocks of order >= kLanczosMinDim take their
/// step from a verified Lanczos estimate (VerifiedStepLanczos: never short, and proven at most
/// 0.1% long, or a full step at most 0.995 of the distance) and from the exact eigenvalue only
/// when that fails.
void MaxSteps(const CompiledProblem& cp, IpmState* s, const BlockMatrix& dX, const BlockMatrix& dZ,
              double cap, double* alpha_x, double* alpha_z);

/// <X, Z> over the non-Zero blocks.
double Complementarity(const CompiledProblem& cp, const BlockMatrix& X, const BlockMatrix& Z);

}  // namespace certigeo::sdp::internal
