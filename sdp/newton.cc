// Newton direction of the interior-point method: scalings, Schur system, per-cone directions.
//
// With dZ = A'(dy) + Rz and dX = G - H(dZ) on every non-Zero block, the equalities
// A(X + dX) = c become  M dy - Bz dxz = A(G - H(Rz)) - rb,  Bz' dy = -Rz_zero,
// with M = sum_k A_k H_k A_k'.  H is HKM on PSD blocks (H(D) = sym(X D Z^-1)), x/z on
// Nonnegative blocks and W^-2 (Nesterov-Todd) on second-order cones.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sdp/dense_la.h"
#include "sdp/eigen_pair.h"
#include "sdp/ipm_state.h"
#include "sdp/lanczos.h"
#include "sdp/schur.h"
#include "sdp/thread_team.h"

namespace certigeo::sdp::internal {

namespace {
// Blocks up to this order allow the extended-precision refinement of SolveNewton (its cost is
// ~n^3 x87 operations per block and per round).
constexpr int kLdRefineMaxDim = 40;
constexpr int kLdRefineMaxVars = 400;
// Larger blocks, below this order, allow it when its long double Schur matrix is cheap: at most
// kLdSchurBudget x87 multiply-adds (~2 ns each) to form and factor, per iterate that needs it,
// and at most kLdSchurShare of the double Schur complement's modelled cost (x87 work runs ~15x
// slower per unit, so 0.2 is ~3x a double iterate).  SDPLIB control4 (blocks 40 and 20,
// m = 231: 2.0e7 and 0.17) then ends solved in 21 iterations instead of stalling at a 1e-6 gap
// after 35 (0.46-0.50 against 0.42 s); control5 (6.1e7, 0.18) would take 4.5x as long (6.4 s) and
// qap7 (1.9e7, 0.36) 9x, both still almost_solved.
constexpr int kLdBudgetMaxDim = 64;
constexpr double kLdSchurBudget = 3e7;
constexpr double kLdSchurShare = 0.2;

// x87 multiply-adds to form the long double Schur matrix (one operator column per variable:
// n^2 per column of A_j in each block, plus the products with A_j's entries) and to factor it.
double LdSchurCost(const CompiledProblem& cp) {
  const double m = cp.m;
  double cost = m * m * m / 3.0;
  for (const auto& b : cp.blocks) {
    const double n = b.cone.dim;
    for (const auto& coef : b.coefs) {
      cost += b.cone.kind == ConeKind::PSD ? n * (n * static_cast<double>(coef.cols.size()) +
                                                  static_cast<double>(coef.full.size()))
                                           : n;
    }
  }
  return cost;
}

// The double Schur complement's modelled cost per iterate (ChooseSchurPaths' units), factor
// included.
double DoubleSchurCost(const CompiledProblem& cp) {
  const double m = cp.m;
  double cost = m * m * m / 3.0;
  for (const auto& b : cp.blocks) cost += b.schur_flops;
  return cost;
}
// Blocks with this many coefficients split AddPsdSchur over the thread team (when the solve
// has one): below, a part is too short to pay for waking the helpers.
constexpr size_t kTeamSchurMinCoefs = 256;
// The long double solve runs when the double one misses A(dX) = rb by this fraction of |rb|.
constexpr double kLdTrigger = 1e-3;
}  // namespace

namespace {

// PSD orders whose step-length congruences use an explicit L^-1 (FormCongruence); smaller
// blocks use triangular solves, larger ones LAPACK's dsygst.
constexpr bool UsesExplicitInverse(int n) { return n >= kBlasMinDim && n < kEigMinDim; }
// Blocks of these orders factor X and Z (and the step lengths' cap tests X + a dX, Z + a dZ)
// in one two-lane pass (CholeskyLowerPair, eigen_pair.h): about the cost of one factor.  Their
// SmallEigWorkspace holds the pair scratch.
constexpr bool UsesPairCholesky(int n) { return n >= kTridiagLaguerreMinDim && n < kCholMinDim; }
static_assert(kCholMinDim <= kEigMinDim, "pair Cholesky orders must have a SmallEigWorkspace");

}  // namespace

void IpmState::Allocate(const CompiledProblem& cp) {
  const int m = cp.m;
  std::vector<Cone> cones;
  for (const auto& b : cp.blocks) cones.push_back(b.cone);
  for (BlockMatrix* bm :
       {&X, &Z, &dX, &dZ, &dX_aff, &dZ_aff, &Rz, &HRz, &G, &T, &op_in, &op_out}) {
    *bm = BlockMatrix::Zeros(cones);
  }
  y = dy = dy_aff = Eigen::VectorXd::Zero(m);
  M = M_copy = Eigen::MatrixXd::Zero(m, m);
  rb = r1 = tmp_m = Eigen::VectorXd::Zero(m);
  scaling.assign(cp.blocks.size(), BlockScaling());
  zero_offset.assign(cp.blocks.size(), -1);
  int nz = 0;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    const int n = block.cone.dim;
    auto& sc = scaling[k];
    const Eigen::Index nc = static_cast<Eigen::Index>(block.coefs.size());
    switch (block.cone.kind) {
      case ConeKind::PSD:
        sc.LX = sc.LZ = sc.Zinv = Eigen::MatrixXd::Zero(n, n);
        if (UsesExplicitInverse(n)) sc.LXinv = sc.LX;
        if (UsesExplicitInverse(n) || block.factored_schur) sc.LZinv = sc.LX;  // shape only
        if (block.factored_schur) {
          sc.schur_u = Eigen::MatrixXd::Zero(n, n * nc);
          sc.schur_b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n) * n, nc);
          if (!block.coef_vars_leading) sc.schur_s = Eigen::MatrixXd::Zero(nc, nc);
        }
        sc.lxinv_valid = sc.lzinv_valid = false;
        sc.work1 = sc.work2 = sc.work3 = Eigen::MatrixXd::Zero(n, n);
        sc.team_work.clear();
        if (team && team->size() > 1 && !block.factored_schur &&
            block.coefs.size() >= kTeamSchurMinCoefs) {
          // The per-entry formula needs kk x n panels (kk = a coef's distinct columns, rounded
          // up to even: AddPsdSchurColumns pads them); only a coef on the dense path needs n x n.
          Eigen::Index rows = 1;
          for (const auto& coef : block.coefs) {
            const auto cols = static_cast<Eigen::Index>(coef.cols.size());
            rows = std::max<Eigen::Index>(rows, coef.dense_schur ? n : cols + (cols & 1));
          }
          sc.team_work.assign(2 * static_cast<size_t>(team->size() - 1),
                              Eigen::MatrixXd::Zero(std::min<Eigen::Index>(rows, n), n));
        }
        sc.pattern.clear();
        sc.sparse_pattern = false;
        if (n >= kLanczosMinDim && !block.factored_schur) {
          // Only here: sorting every entry costs more than a small solve (rand22d: 22k entries).
          for (const auto& e : block.flat) sc.pattern.push_back(e.offset);
          std::sort(sc.pattern.begin(), sc.pattern.end());
          sc.pattern.erase(std::unique(sc.pattern.begin(), sc.pattern.end()), sc.pattern.end());
          // LongDoubleApply reads all of G: it must never run on a pattern-only block.
          static_assert(kLdBudgetMaxDim <= kLanczosMinDim && kLdRefineMaxDim <= kLanczosMinDim);
          // Forming the pattern costs 4 n flops an entry against 2 n^3 for the product it
          // saves, but in short dots that run ~15x slower than dgemm: theta4 (10% of the
          // entries) lost 3%, mcp, maxG and thetaG (under 1%) gain 10-20%.
          sc.sparse_pattern = sc.pattern.size() * 32 <= static_cast<size_t>(n) * n;
        }
        sc.g_fused = false;
        if (sc.sparse_pattern) sc.corr_pt = sc.work1;
        if (n >= kEigMinDim) {
          sc.eigws.Allocate(n);
          if (n >= kLanczosMinDim) sc.lanczos.Allocate(n);
        } else {
          sc.small_eig.Allocate(n);
        }
        break;
      case ConeKind::Nonnegative:
        sc.h = Eigen::VectorXd::Zero(n);
        sc.sub = Eigen::MatrixXd::Zero(nc, nc);
        sc.tmp = Eigen::MatrixXd::Zero(n, nc);
        break;
      case ConeKind::SecondOrder:
        sc.soc.w = sc.soc.lambda = Eigen::VectorXd::Zero(n);
        sc.u = Eigen::VectorXd::Zero(n);
        sc.g = Eigen::VectorXd::Zero(nc);
        sc.v1 = sc.v2 = sc.v3 = Eigen::VectorXd::Zero(n);
        break;
      case ConeKind::Zero:
        zero_offset[k] = nz;
        nz += n;
        break;
    }
  }
  Bz = Eigen::MatrixXd::Zero(m, nz);
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    if (zero_offset[k] < 0) continue;
    for (const auto& coef : cp.blocks[k].coefs) {
      for (const auto& e : coef.upper) Bz(coef.var, zero_offset[k] + e.row) += e.value;
    }
  }
  MtBz = Eigen::MatrixXd::Zero(m, nz);
  K = Eigen::MatrixXd::Zero(nz, nz);
  r2 = dxz = tmp_nz = dxz_corr = Eigen::VectorXd::Zero(nz);
  dy_corr = Eigen::VectorXd::Zero(m);
  dy_before_cg = Eigen::VectorXd::Zero(m);
  int max_sq = 0;
  int max_psd = 0;
  for (const auto& b : cp.blocks) {
    const int n = b.cone.dim;
    max_sq = std::max(max_sq, b.cone.kind == ConeKind::PSD ? n * n : n);
    if (b.cone.kind == ConeKind::PSD) max_psd = std::max(max_psd, n);
  }
  const double ld_cost = LdSchurCost(cp);
  ld_refine = nz == 0 && ((max_psd < kLdRefineMaxDim && m <= kLdRefineMaxVars) ||
                          (max_psd < kLdBudgetMaxDim && ld_cost <= kLdSchurBudget &&
                           ld_cost <= kLdSchurShare * DoubleSchurCost(cp)));
  ld_dz.assign(max_sq, 0.0L);
  ld_t.assign(max_sq, 0.0L);
  ld_dx.assign(max_sq, 0.0L);
  ld_dy.assign(m, 0.0L);
  ld_live.assign(max_sq, 0);  // PSD: indices of the nonzero columns of dz
  ld_rows.assign(max_sq, 0);  // ... and of the nonzero rows of one of them
  ld_best.assign(m, 0.0L);
  ld_r.assign(m, 0.0L);
  ld_schur.assign(ld_refine ? static_cast<size_t>(m) * m : 0, 0.0L);
  ld_diag.assign(m, 0.0L);
  pcg_r = pcg_z = pcg_p = pcg_q = pcg_x = Eigen::VectorXd::Zero(m);
  costly_operator = false;
  for (const auto& b : cp.blocks) {
    costly_operator = costly_operator || b.factored_schur ||
                      (b.cone.kind == ConeKind::PSD && b.cone.dim >= kLanczosMinDim);
  }
}

namespace {

// Blocks of order <= kSmallDim take raw-array loops instead of Eigen's dynamic-size dispatch.
constexpr int kSmallDim = 8;

// C = A B for n x n column-major arrays (C distinct from A, B); N > 0 fixes n = N at compile
// time (same operations, unrolled).
template <int N>
inline void MulSmallN(const double* A, const double* B, int n_runtime, double* C) {
  const int n = N > 0 ? N : n_runtime;
  for (int j = 0; j < n; ++j) {
    const double* bc = B + j * n;
    double* cc = C + j * n;
    for (int i = 0; i < n; ++i) cc[i] = A[i] * bc[0];
    for (int k = 1; k < n; ++k) {
      const double bk = bc[k];
      const double* ac = A + k * n;
      for (int i = 0; i < n; ++i) cc[i] += ac[i] * bk;
    }
  }
}

inline void MulSmall(const double* A, const double* B, int n, double* C) {
  if (n == 4) {
    MulSmallN<4>(A, B, n, C);
  } else {
    MulSmallN<0>(A, B, n, C);
  }
}

// out = 0.5 (out + out') in place, one pass over the lower triangle: each pair (i, j), (j, i)
// gets the same rounded value as Eigen's out = 0.5 (out + out.transpose()) (addition commutes).
inline void SymmetrizeInPlace(double* out, int n) {
  for (int j = 0; j < n; ++j) {
    out[j + j * n] = (out[j + j * n] + out[j + j * n]) * 0.5;
    for (int i = j + 1; i < n; ++i) {
      const double v = (out[i + j * n] + out[j + i * n]) * 0.5;
      out[i + j * n] = v;
      out[j + i * n] = v;
    }
  }
}

// sym(A B C) into out, A, C symmetric; work is scratch.  Used for H(D) = sym(X D Z^-1).
void SymTripleProduct(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                      Eigen::MatrixXd* work, Eigen::MatrixXd* out) {
  if (A.rows() <= kSmallDim) {
    const int n = static_cast<int>(A.rows());
    MulSmall(A.data(), B.data(), n, work->data());
    MulSmall(work->data(), C.data(), n, out->data());
    SymmetrizeInPlace(out->data(), n);
    return;
  }
  if (A.rows() >= kBlasMinDim) {
    Gemm(false, false, 1.0, A, B, 0.0, work);
    Gemm(false, false, 1.0, *work, C, 0.0, out);
  } else {
    work->noalias() = A * B;
    out->noalias() = (*work) * C;
  }
  SymmetrizeInPlace(out->data(), static_cast<int>(A.rows()));
}

// out(o) = sym(M Zinv)(o) at the offsets o = a + b n of `pattern` only, from Mt = M'
// (row a of M is column a of Mt, so both dots run down contiguous columns).
void SymProductAtPattern(const Eigen::MatrixXd& Mt, const Eigen::MatrixXd& Zinv,
                         const std::vector<int>& pattern, Eigen::MatrixXd* out) {
  const Eigen::Index n = Mt.rows();
  double* od = out->data();
  for (const int o : pattern) {
    const Eigen::Index a = o % n, b = o / n;
    const double ab = Mt.col(a).dot(Zinv.col(b));
    od[o] = a == b ? ab : 0.5 * (ab + Mt.col(b).dot(Zinv.col(a)));
  }
}

// Lower Cholesky factor of the lower triangle of A, n <= kSmallDim; strict upper part zeroed.
// Same operations in the same order as Eigen's unblocked LLT (checked bitwise for n <= 8):
// d = a_jj - (sum of squares), l_ij = (a_ij - (dot product)) / l_jj, sums taken left to right.
bool CholeskyLowerSmall(const double* A, int n, double* L) {
  for (int j = 0; j < n; ++j) {
    double d = A[j + j * n];
    if (j > 0) {
      double sq = L[j] * L[j];
      for (int k = 1; k < j; ++k) sq += L[j + k * n] * L[j + k * n];
      d -= sq;
    }
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    L[j + j * n] = ljj;
    for (int i = 0; i < j; ++i) L[i + j * n] = 0.0;
    for (int i = j + 1; i < n; ++i) {
      double v = A[i + j * n];
      if (j > 0) {
        double t = L[i] * L[j];
        for (int k = 1; k < j; ++k) t += L[i + k * n] * L[j + k * n];
        v -= t;
      }
      L[i + j * n] = v / ljj;
    }
  }
  return true;
}

// Blocks up to this order get Z^-1 from InverseFromCholeskySmall (bitwise equal to Eigen's two
// triangular solves there; beyond, Eigen's panel blocking changes the summation order).
constexpr int kSmallInverseDim = 4;

// Zinv = L^-T L^-1 from a lower factor: Z = I, Z = L^-1 Z (column-oriented, reciprocal pivots),
// Z = L^-T Z (dot-product form), as Eigen's triangular solves do for n <= kSmallInverseDim.
void InverseFromCholeskySmall(const double* L, int n, double* Z) {
  for (int i = 0; i < n * n; ++i) Z[i] = 0.0;
  for (int i = 0; i < n; ++i) Z[i + i * n] = 1.0;
  LowerSolveInPlace(L, n, Z);
  for (int i = n - 1; i >= 0; --i) {
    const double a = 1.0 / L[i + i * n];
    for (int j = 0; j < n; ++j) {
      double* z = Z + j * n;
      double b = 0.0;
      for (int r = i + 1; r < n; ++r) b += L[r + i * n] * z[r];
      z[i] = (z[i] - b) * a;
    }
  }
}

bool CholeskyLower(const Eigen::MatrixXd& A, Eigen::MatrixXd* L) {
  if (A.rows() <= kSmallDim) {
    return CholeskyLowerSmall(A.data(), static_cast<int>(A.rows()), L->data());
  }
  if (A.rows() >= kCholMinDim) return CholeskyLowerLapack(A, L);
  *L = A;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(*L);
  if (llt.info() != Eigen::Success) return false;
  L->triangularView<Eigen::StrictlyUpper>().setZero();
  return true;
}

// H(D) for one block into out (same shape as D).
void ApplyH(const CompiledBlock& block, BlockScaling* sc, const Eigen::MatrixXd& X,
            const Eigen::MatrixXd& D, Eigen::MatrixXd* out) {
  switch (block.cone.kind) {
    case ConeKind::PSD: SymTripleProduct(X, D, sc->Zinv, &sc->work3, out); break;
    case ConeKind::Nonnegative: out->col(0) = sc->h.cwiseProduct(D.col(0)); break;
    case ConeKind::SecondOrder: SocApplyWinvSquared(sc->u, sc->inv_eta2, D.col(0), out->col(0)); break;
    case ConeKind::Zero: out->setZero(); break;
  }
}

// AddPsdSchur with its coefs split over the team: the pairs of coef q are formed with q, so
// part t takes q in [nc sqrt(t / T), nc sqrt((t + 1) / T)) (about equal numbers of pairs).
struct SchurTeamTask {
  const CompiledBlock* block = nullptr;
  const Eigen::MatrixXd* X = nullptr;
  const Eigen::MatrixXd* Zinv = nullptr;
  Eigen::MatrixXd* M = nullptr;
  BlockScaling* sc = nullptr;
};

void AddPsdSchurPart(void* context, int t, int parts) {
  const auto& task = *static_cast<const SchurTeamTask*>(context);
  const long nc = static_cast<long>(task.block->coefs.size());
  Eigen::MatrixXd* w1 = t == 0 ? &task.sc->work1 : &task.sc->team_work[2 * (t - 1)];
  Eigen::MatrixXd* w2 = t == 0 ? &task.sc->work2 : &task.sc->team_work[2 * (t - 1) + 1];
  AddPsdSchurColumns(*task.block, *task.X, *task.Zinv,
                     static_cast<size_t>(TriangularPartBegin(nc, t, parts)),
                     static_cast<size_t>(TriangularPartBegin(nc, t + 1, parts)), task.M, w1, w2);
}

}  // namespace

bool FactorNewtonSystem(const CompiledProblem& cp, IpmState* s) {
  s->ld_schur_state = 0;  // predictor and corrector share one long double factor per iterate
  s->hrz_valid = false;   // ... and one H(Rz)
  s->M.setZero();
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    auto& sc = s->scaling[k];
    const Eigen::MatrixXd& X = s->X.blocks[k];
    const Eigen::MatrixXd& Z = s->Z.blocks[k];
    switch (block.cone.kind) {
      case ConeKind::PSD: {
        if (UsesPairCholesky(block.cone.dim)) {
          bool x_ok = false, z_ok = false;
          CholeskyLowerPair(block.cone.dim, X.data(), nullptr, Z.data(), nullptr, 0.0,
                            sc.LX.data(), sc.LZ.data(), &x_ok, &z_ok,
                            sc.small_eig.pair_work.data());
          if (!x_ok || !z_ok) return false;
        } else if (!CholeskyLower(X, &sc.LX) || !CholeskyLower(Z, &sc.LZ)) {
          return false;
        }
        sc.lxinv_valid = sc.lzinv_valid = false;
        if (block.cone.dim <= kSmallInverseDim) {
          InverseFromCholeskySmall(sc.LZ.data(), block.cone.dim, sc.Zinv.data());
        } else if (block.cone.dim >= kCholMinDim) {
          if (!InverseFromCholeskyLower(sc.LZ, &sc.Zinv)) return false;
        } else if (UsesExplicitInverse(block.cone.dim)) {
          // L^-1 by dtrtri (the step lengths keep it), then Z^-1 = L^-T L^-1 by one dgemm, as
          // dpotri does it, instead of Eigen's two triangular solves with n right-hand sides
          // (8% of rand22's solve in perf; this path: A/B 0.98).  The upper triangle is mirrored
          // so that Z^-1 is symmetric bit for bit, whatever the kernel's summation order per tile.
          if (!InvertLowerTriangular(sc.LZ, &sc.LZinv)) return false;
          sc.lzinv_valid = true;
          Gemm(true, false, 1.0, sc.LZinv, sc.LZinv, 0.0, &sc.Zinv);
          const Eigen::Index n = block.cone.dim;
          for (Eigen::Index j = 0; j < n; ++j) {
            for (Eigen::Index i = j + 1; i < n; ++i) sc.Zinv(i, j) = sc.Zinv(j, i);
          }
        } else {
          sc.Zinv.setIdentity();
          sc.LZ.triangularView<Eigen::Lower>().solveInPlace(sc.Zinv);
          sc.LZ.triangularView<Eigen::Lower>().transpose().solveInPlace(sc.Zinv);
        }
        if (block.factored_schur) {
          if (!sc.lzinv_valid) {
            if (!InvertLowerTriangular(sc.LZ, &sc.LZinv)) return false;
            sc.lzinv_valid = true;
          }
          AddPsdSchurFactored(block, sc.LX, sc.LZinv, &s->M, &sc.schur_u, &sc.schur_b,
                              &sc.schur_s);
        } else if (!sc.team_work.empty()) {
          SchurTeamTask task{&block, &X, &sc.Zinv, &s->M, &sc};
          s->team->Run(AddPsdSchurPart, &task);
        } else {
          AddPsdSchur(block, X, sc.Zinv, &s->M, &sc.work1, &sc.work2);
        }
        break;
      }
      case ConeKind::Nonnegative:
        if ((X.array() <= 0.0).any() || (Z.array() <= 0.0).any()) return false;
        sc.h = X.col(0).cwiseQuotient(Z.col(0));
        AddDiagonalSchur(block, sc.h, &s->M, &sc.sub, &sc.tmp);
        break;
      case ConeKind::SecondOrder:
        if (!ComputeSocScaling(X.col(0), Z.col(0), &sc.soc)) return false;
        SocWinvSquaredFactors(sc.soc, &sc.u, &sc.inv_eta2);
        AddSocSchur(block, sc.u, sc.inv_eta2, &s->M, &sc.g);
        break;
      case ConeKind::Zero: break;
    }
  }
  const Eigen::Index nz = s->Bz.cols();
  if (nz > 0) {
    // Augmented Lagrangian term keeps M + rho Bz Bz' definite when the cones leave some
    // directions of y free; exact because Bz' dy is prescribed.
    const double mscale = std::max(1e-8, s->M.diagonal().cwiseAbs().maxCoeff());
    const double bscale = std::max(1e-12, s->Bz.rowwise().squaredNorm().maxCoeff());
    s->rho = mscale / bscale;
    s->M.triangularView<Eigen::Upper>() += s->rho * (s->Bz * s->Bz.transpose());
  }
  // Tiny relative regularization guards against round-off indefiniteness.
  // When the factorization still fails (M numerically indefinite near the end of an
  // ill-posed solve), retry with larger shifts: the refinement of SolveNewton works against the
  // exact operator, so the factor only needs to be a good preconditioner.
  const double dscale = std::max(1.0, s->M.diagonal().cwiseAbs().maxCoeff());
  s->M_copy.triangularView<Eigen::Upper>() = s->M.triangularView<Eigen::Upper>();
  bool factored = false;
  double reg = 1e-14 * dscale;
  for (int attempt = 0; attempt < 4 && !factored; ++attempt, reg *= 1e3) {
    if (attempt > 0) {
      s->M.triangularView<Eigen::Upper>() = s->M_copy.triangularView<Eigen::Upper>();
    }
    s->M.diagonal().array() += reg;
    factored = CholeskyUpper(&s->M, s->team);
  }
  if (!factored) return false;
  if (nz > 0) {
    s->MtBz = s->Bz;
    CholeskySolveUpper(s->M, s->MtBz);
    s->K.noalias() = s->Bz.transpose() * s->MtBz;
    s->K.diagonal().array() += 1e-13 * std::max(1.0, s->K.diagonal().maxCoeff());
    if (!CholeskyUpper(&s->K)) return false;
  }
  return true;
}

void FormComplementarityRhs(const CompiledProblem& cp, IpmState* s, double sigma_mu,
                            bool corrector) {
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    auto& sc = s->scaling[k];
    const Eigen::MatrixXd& X = s->X.blocks[k];
    Eigen::MatrixXd& G = s->G.blocks[k];
    switch (block.cone.kind) {
      case ConeKind::PSD:
        sc.g_fused = false;
        if (!corrector) {
          G = -X;
        } else if (sc.sparse_pattern) {
          // G only where A(.) reads it; RecoverDirection forms dX from P' in one product.
          Gemm(false, false, 1.0, s->dZ_aff.blocks[k], s->dX_aff.blocks[k], 0.0, &sc.corr_pt);
          SymProductAtPattern(sc.corr_pt, sc.Zinv, sc.pattern, &G);
          double* g = G.data();
          const double* zi = sc.Zinv.data();
          const double* x = X.data();
          for (const int o : sc.pattern) g[o] = sigma_mu * zi[o] - g[o] - x[o];
          sc.g_fused = true;
          sc.g_sigma_mu = sigma_mu;
        } else {
          // G = sym((sigma mu I - dXa dZa) Z^-1) - X
          if (block.cone.dim <= kSmallDim) {
            const int n = block.cone.dim;
            MulSmall(s->dX_aff.blocks[k].data(), s->dZ_aff.blocks[k].data(), n, sc.work1.data());
            MulSmall(sc.work1.data(), sc.Zinv.data(), n, G.data());
            double* g = G.data();
            const double* zi = sc.Zinv.data();
            const double* x = X.data();
            for (int i = 0; i < n * n; ++i) g[i] = sigma_mu * zi[i] - g[i];
            SymmetrizeInPlace(g, n);
            for (int i = 0; i < n * n; ++i) g[i] -= x[i];
            break;
          }
          if (block.cone.dim >= kBlasMinDim) {
            Gemm(false, false, 1.0, s->dX_aff.blocks[k], s->dZ_aff.blocks[k], 0.0, &sc.work1);
            G = sigma_mu * sc.Zinv;
            Gemm(false, false, -1.0, sc.work1, sc.Zinv, 1.0, &G);
          } else {
            sc.work1.noalias() = s->dX_aff.blocks[k] * s->dZ_aff.blocks[k];
            G.noalias() = -sc.work1 * sc.Zinv;
            G.noalias() += sigma_mu * sc.Zinv;
          }
          sc.work1 = G.transpose();
          G += sc.work1;
          G *= 0.5;
          G -= X;
        }
        break;
      case ConeKind::Nonnegative: {
        const Eigen::MatrixXd& Z = s->Z.blocks[k];
        if (!corrector) {
          G = -X;
        } else {
          G.col(0) = ((sigma_mu - s->dX_aff.blocks[k].col(0).array() *
                                      s->dZ_aff.blocks[k].col(0).array()) /
                      Z.col(0).array()).matrix() - X.col(0);
        }
        break;
      }
      case ConeKind::SecondOrder:
        if (!corrector) {
          G = -X;
        } else {
          // G = W^-1 Arw(lambda)^-1 (sigma mu e - lambda o lambda - (W dXa) o (W^-1 dZa))
          SocApplyW(sc.soc, s->dX_aff.blocks[k].col(0), sc.v1);
          SocApplyWinv(sc.soc, s->dZ_aff.blocks[k].col(0), sc.v2);
          JordanProduct(sc.v1, sc.v2, sc.v3);
          JordanProduct(sc.soc.lambda, sc.soc.lambda, sc.v1);
          sc.v3 = -sc.v3 - sc.v1;
          sc.v3[0] += sigma_mu;
          ArrowSolve(sc.soc.lambda, sc.v3, sc.v2);
          SocApplyWinv(sc.soc, sc.v2, G.col(0));
        }
        break;
      case ConeKind::Zero: G.setZero(); break;
    }
  }
}

namespace {

// Solves [M -Bz; Bz' 0] [dy; dxz] = [r1; r2] with the factors from FactorNewtonSystem.
void SolveSchur(IpmState* s, const Eigen::VectorXd& r1, const Eigen::VectorXd& r2,
                Eigen::VectorXd* dy, Eigen::VectorXd* dxz) {
  if (s->Bz.cols() == 0) {
    *dy = r1;
    CholeskySolveUpper(s->M, *dy);
    return;
  }
  dy->noalias() = s->rho * (s->Bz * r2);
  *dy += r1;
  CholeskySolveUpper(s->M, *dy);                    // v = Mt^-1 (r1 + rho Bz r2)
  *dxz = r2;
  dxz->noalias() -= s->Bz.transpose() * (*dy);
  CholeskySolveUpper(s->K, *dxz);                   // dxz = K^-1 (r2 - Bz' v)
  dy->noalias() += s->MtBz * (*dxz);
}

// dZ = A'(dy) + Rz, dX = G - H(dZ); Zero blocks take dxz.
void RecoverDirection(const CompiledProblem& cp, IpmState* s, const Eigen::VectorXd& dy,
                      BlockMatrix* dX, BlockMatrix* dZ) {
  ApplyAdjoint(cp, dy, dZ, /*subtract_a0=*/false);
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    if (block.cone.kind == ConeKind::Zero) {
      dZ->blocks[k].setZero();
      dX->blocks[k].col(0) = s->dxz.segment(s->zero_offset[k], block.cone.dim);
      continue;
    }
    dZ->blocks[k] += s->Rz.blocks[k];
    auto& sc = s->scaling[k];
    if (block.cone.kind == ConeKind::PSD && sc.g_fused) {
      // dX = G - sym(X dZ Zinv) with G = sigma_mu Zinv - sym(P Zinv) - X: one product with
      // (P + X dZ) instead of one for P (FormComplementarityRhs) and one for X dZ.
      Eigen::MatrixXd& R = sc.work3;
      R = sc.corr_pt;                                                   // P'
      Gemm(false, false, 1.0, dZ->blocks[k], s->X.blocks[k], 1.0, &R);  // (P + X dZ)'
      Gemm(true, false, 1.0, R, sc.Zinv, 0.0, &s->T.blocks[k]);         // (P + X dZ) Zinv
      Eigen::MatrixXd& T = s->T.blocks[k];
      Eigen::MatrixXd& D = dX->blocks[k];
      D = sc.g_sigma_mu * sc.Zinv - s->X.blocks[k];
      D -= 0.5 * (T + T.transpose());  // one sum per entry pair: dX stays exactly symmetric
      continue;
    }
    ApplyH(block, &sc, s->X.blocks[k], dZ->blocks[k], &s->T.blocks[k]);
    dX->blocks[k] = s->G.blocks[k] - s->T.blocks[k];
  }
}

// q = A(H(A'(v))) over the cone blocks (the Schur operator applied exactly, no Zero blocks).
void ApplyOperator(const CompiledProblem& cp, IpmState* s, const Eigen::VectorXd& v,
                   Eigen::VectorXd* q) {
  ApplyAdjoint(cp, v, &s->op_in, /*subtract_a0=*/false);
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    ApplyH(cp.blocks[k], &s->scaling[k], s->X.blocks[k], s->op_in.blocks[k],
           &s->op_out.blocks[k]);
  }
  ApplyForward(cp, s->op_out, q);
}

constexpr int kPcgMaxIter = 10;
// Misses of A(dX) = rb below this fraction of s->ld_floor are not refined (SolveNewton).
constexpr double kRefineFloorFraction = 0.01;

// ---- Extended precision (long double) Newton solve, the fallback for ill-posed problems ----
// In double, dZ = A'(dy) + Rz carries an absolute error of eps |A| |dy|, and H amplifies it by
// |X| |Z^-1|.  In ill-posed problems (SDPLIB hinf: |y| ~ 1e4, Z^-1 ~ 1e7) that error dominates
// A(dX) - rb, so the X step is cut short and the equality residual stalls.  The fallback keeps
// dy, dZ and dX in long double until they are stored, and solves with the Schur matrix of the
// same long double operator, so the direction meets A(dX) = rb to long double accuracy.

// Linear part: out = Op(v) = A(H(A'(v))).  Affine (v = dy): dZ = A'(v) + Rz, dX = G - H(dZ),
// stored rounded, and out = A(dX) - rb.  `unit` >= 0 means v = e_unit (only its coefs are read).
void LongDoubleApply(const CompiledProblem& cp, IpmState* s, const long double* v, int unit,
                     bool affine, BlockMatrix* dX, BlockMatrix* dZ, long double* out) {
  for (int i = 0; i < cp.m; ++i) out[i] = 0.0L;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    const int n = block.cone.dim;
    const bool psd = block.cone.kind == ConeKind::PSD;
    const int len = psd ? n * n : n;
    long double* dz = s->ld_dz.data();
    long double* dx = s->ld_dx.data();
    const double* rz = s->Rz.blocks[k].data();
    for (int i = 0; i < len; ++i) dz[i] = affine ? rz[i] : 0.0L;
    bool touched = affine;
    if (unit >= 0) {
      for (const auto& coef : block.coefs) {
        if (coef.var != unit) continue;
        touched = true;
        for (const auto& e : coef.upper) {
          dz[psd ? e.row + e.col * n : e.row] += e.value;
          if (psd && e.row != e.col) dz[e.col + e.row * n] += e.value;
        }
      }
    } else {
      touched = touched || !block.flat.empty();
      for (const auto& e : block.flat) dz[e.offset] += e.value * v[e.var];
    }
    if (!touched) continue;
    const double* g = s->G.blocks[k].data();
    const auto& sc = s->scaling[k];
    switch (block.cone.kind) {
      case ConeKind::PSD: {
        // t = X dz, then dx = -sym(t Z^-1) (+ G).
        long double* t = s->ld_t.data();
        const double* x = s->X.blocks[k].data();
        const double* zi = sc.Zinv.data();
        // Columns of dz that are zero (most of them for a single A_j) give zero columns of t,
        // which the second product skips.
        int* live = s->ld_live.data();
        int num_live = 0;
        for (int j = 0; j < n; ++j) {
          bool nonzero = false;
          for (int l = 0; l < n && !nonzero; ++l) nonzero = dz[l + j * n] != 0.0L;
          if (nonzero) live[num_live++] = j;
        }
        // Every entry is summed in the order of the plain dot product (l, then q, ascending),
        // so the result does not depend on the loop structure: zero entries of dz are skipped
        // (x * 0 added to a sum that starts at +0 never changes it), and the second product
        // keeps four sums in registers (x87 80-bit loads and stores are slow: updating dx
        // column by column in memory was twice as slow as the dot form, four sums at once are
        // 1.4x faster than it).
        int* rows = s->ld_rows.data();
        for (int q = 0; q < num_live; ++q) {
          const int j = live[q];
          const long double* dzj = dz + j * n;
          int num_rows = 0;
          for (int l = 0; l < n; ++l) {
            if (dzj[l] != 0.0L) rows[num_rows++] = l;
          }
          for (int i = 0; i < n; ++i) {
            long double acc = 0.0L;
            for (int r = 0; r < num_rows; ++r) acc += x[i + rows[r] * n] * dzj[rows[r]];
            t[i + j * n] = acc;
          }
        }
        for (int j = 0; j < n; ++j) {
          const double* zij = zi + j * n;
          int i = 0;
          for (; i + 3 < n; i += 4) {
            long double a0 = 0.0L, a1 = 0.0L, a2 = 0.0L, a3 = 0.0L;
            for (int q = 0; q < num_live; ++q) {
              const double z = zij[live[q]];
              const long double* tq = t + live[q] * n + i;
              a0 += tq[0] * z;
              a1 += tq[1] * z;
              a2 += tq[2] * z;
              a3 += tq[3] * z;
            }
            dx[i + j * n] = a0;
            dx[i + 1 + j * n] = a1;
            dx[i + 2 + j * n] = a2;
            dx[i + 3 + j * n] = a3;
          }
          for (; i < n; ++i) {
            long double acc = 0.0L;
            for (int q = 0; q < num_live; ++q) acc += t[i + live[q] * n] * zij[live[q]];
            dx[i + j * n] = acc;
          }
        }
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i <= j; ++i) {
            const long double h = 0.5L * (dx[i + j * n] + dx[j + i * n]);
            dx[i + j * n] = (affine ? g[i + j * n] : 0.0L) - h;
            dx[j + i * n] = (affine ? g[j + i * n] : 0.0L) - h;
          }
        }
        break;
      }
      case ConeKind::Nonnegative:
        for (int i = 0; i < n; ++i) dx[i] = (affine ? g[i] : 0.0L) - sc.h[i] * dz[i];
        break;
      case ConeKind::SecondOrder: {
        long double uv = 0.0L;
        for (int i = 0; i < n; ++i) uv += sc.u[i] * dz[i];
        for (int i = 0; i < n; ++i) {
          const long double jv = i == 0 ? dz[0] : -dz[i];
          dx[i] = (affine ? g[i] : 0.0L) - (2.0L * uv * sc.u[i] - jv) * sc.inv_eta2;
        }
        break;
      }
      case ConeKind::Zero: break;
    }
    if (affine) {
      double* dxd = dX->blocks[k].data();
      double* dzd = dZ->blocks[k].data();
      for (int i = 0; i < len; ++i) {
        dxd[i] = static_cast<double>(dx[i]);
        dzd[i] = static_cast<double>(dz[i]);
      }
    }
    if (unit >= 0) {
      // One column of the symmetric Schur matrix: only rows i <= unit (coefs are in var order).
      for (const auto& coef : block.coefs) {
        if (coef.var > unit) break;
        long double acc = 0.0L;
        for (const auto& e : coef.upper) {
          acc += e.value * (psd && e.row != e.col ? dx[e.row + e.col * n] + dx[e.col + e.row * n]
                                                  : dx[psd ? e.row + e.col * n : e.row]);
        }
        out[coef.var] += acc;
      }
    } else {
      for (const auto& e : block.flat) out[e.var] += e.value * dx[e.offset];
    }
  }
  // out holds A(dx); the linear part has dx = -H(A'v).
  for (int i = 0; i < cp.m; ++i) out[i] = affine ? out[i] - s->rb[i] : -out[i];
}

long double LdNorm(const long double* v, int m) {
  long double sq = 0.0L;
  for (int i = 0; i < m; ++i) sq += v[i] * v[i];
  return std::sqrt(sq);
}

// Cholesky M = U'U of the m x m column-major matrix in place, on the upper triangle (the strict
// lower one is not touched); false if not positive definite.  U(k, j) sits at a[k + j m], so
// every inner product runs down two contiguous columns: the row-oriented form of the same
// recurrence read L(j, k) = U(k, j) with stride m and was bound by cache misses (control5,
// m = 351: 0.15 s per factor).  The operations and their order are those of the lower form.
bool LdCholesky(long double* a, int m) {
  for (int j = 0; j < m; ++j) {
    long double* uj = a + static_cast<long>(j) * m;
    long double d = uj[j];
    for (int k = 0; k < j; ++k) d -= uj[k] * uj[k];
    if (!(d > 0.0L)) return false;
    const long double ujj = std::sqrt(d);
    uj[j] = ujj;
    for (int i = j + 1; i < m; ++i) {
      long double* ui = a + static_cast<long>(i) * m;
      long double v = ui[j];
      for (int k = 0; k < j; ++k) v -= ui[k] * uj[k];
      ui[j] = v / ujj;
    }
  }
  return true;
}

// b = (U'U)^-1 b with U from LdCholesky.
void LdCholeskySolve(const long double* u, int m, long double* b) {
  for (int i = 0; i < m; ++i) {
    const long double* ui = u + static_cast<long>(i) * m;
    long double v = b[i];
    for (int k = 0; k < i; ++k) v -= ui[k] * b[k];
    b[i] = v / ui[i];
  }
  for (int i = m - 1; i >= 0; --i) {
    long double v = b[i];
    for (int k = i + 1; k < m; ++k) v -= u[i + static_cast<long>(k) * m] * b[k];
    b[i] = v / u[i + static_cast<long>(i) * m];
  }
}

// Replaces (dy, dX, dZ) by the long double solution when it has the smaller equality miss
// |A(dX) - rb|; `miss` is the double path's.  Returns the miss of the direction kept.
double LongDoubleNewton(const CompiledProblem& cp, IpmState* s, double tol, double miss,
                        Eigen::VectorXd* dy, BlockMatrix* dX, BlockMatrix* dZ) {
  const int m = cp.m;
  long double* M = s->ld_schur.data();
  if (s->ld_schur_state == 0) {
    for (int j = 0; j < m; ++j) {
      LongDoubleApply(cp, s, nullptr, j, false, dX, dZ, M + static_cast<long>(j) * m);
    }
    // Column j holds rows i <= j, the upper triangle LdCholesky works on.  A copy in the strict
    // lower triangle and the saved diagonal restore M for a retry with a shift.
    const auto restore_upper = [M, m] {
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < j; ++i) {
          M[i + static_cast<long>(j) * m] = M[j + static_cast<long>(i) * m];
        }
      }
    };
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < j; ++i) M[j + static_cast<long>(i) * m] = M[i + static_cast<long>(j) * m];
    }
    // Near the end of an ill-posed solve the long double M can still be numerically singular
    // (hinf14: cond(X) cond(Z^-1) ~ 1e16+).  Then factor it with a small diagonal shift: the
    // refinement below works against the exact operator, so the shifted factor only has to be
    // a good preconditioner, as in the double path.
    long double* diag = s->ld_diag.data();
    long double dmax = 0.0L;
    for (int j = 0; j < m; ++j) {
      diag[j] = M[j + static_cast<long>(j) * m];
      dmax = std::max(dmax, std::abs(diag[j]));
    }
    s->ld_schur_state = -1;
    long double shift = 0.0L;
    for (int attempt = 0; attempt < 4; ++attempt) {
      if (attempt > 0) {
        shift = (attempt == 1 ? 1e-17L : shift * 1e3L) * std::max(1.0L, dmax);
        restore_upper();
        for (int j = 0; j < m; ++j) M[j + static_cast<long>(j) * m] = diag[j] + shift;
      }
      if (LdCholesky(M, m)) {
        s->ld_schur_state = attempt == 0 ? 1 : 2;
        break;
      }
    }
  }
  if (s->ld_schur_state < 0) return miss;
  long double* ldy = s->ld_dy.data();
  long double* kept = s->ld_best.data();
  long double* r = s->ld_r.data();
  for (int i = 0; i < m; ++i) ldy[i] = (*dy)[i];
  // Refinement from the double direction: dy += Op^-1 (A(dX) - rb), residual in long double.
  long double best = std::numeric_limits<long double>::infinity();
  // A shifted factor needs more rounds: each removes only part of the error in the directions
  // of Op's eigenvalues below the shift.
  const int rounds = s->ld_schur_state == 2 ? 8 : 4;
  for (int round = 0; round < rounds; ++round) {
    LongDoubleApply(cp, s, ldy, -1, true, dX, dZ, r);
    const long double now = LdNorm(r, m);
    if (!(now < best)) break;
    best = now;
    std::copy(ldy, ldy + m, kept);
    if (now <= tol) break;
    LdCholeskySolve(M, m, r);
    for (int i = 0; i < m; ++i) ldy[i] += r[i];
  }
  if (!(best < miss)) return miss;  // the caller recomputes its own direction
  for (int i = 0; i < m; ++i) (*dy)[i] = static_cast<double>(kept[i]);
  LongDoubleApply(cp, s, kept, -1, true, dX, dZ, r);
  return static_cast<double>(LdNorm(r, m));
}

}  // namespace

void SolveNewton(const CompiledProblem& cp, IpmState* s, Eigen::VectorXd* dy, BlockMatrix* dX,
                 BlockMatrix* dZ) {
  // T = G - H(Rz) on cone blocks; r1 = A(T) - rb.  H(Rz) is the same for the predictor and the
  // corrector of one iterate.
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    if (block.cone.kind == ConeKind::Zero) {
      s->T.blocks[k].setZero();
      continue;
    }
    auto& sc = s->scaling[k];
    if (block.cone.kind == ConeKind::PSD && sc.sparse_pattern) {
      // Only A(T) is read: H(Rz) and T on the pattern, from (X Rz)' = Rz X.
      if (!s->hrz_valid) {
        Gemm(false, false, 1.0, s->Rz.blocks[k], s->X.blocks[k], 0.0, &sc.work3);
        SymProductAtPattern(sc.work3, sc.Zinv, sc.pattern, &s->HRz.blocks[k]);
      }
      double* t = s->T.blocks[k].data();
      const double* g = s->G.blocks[k].data();
      const double* h = s->HRz.blocks[k].data();
      for (const int o : sc.pattern) t[o] = g[o] - h[o];
      continue;
    }
    if (!s->hrz_valid) {
      ApplyH(block, &sc, s->X.blocks[k], s->Rz.blocks[k], &s->HRz.blocks[k]);
    }
    s->T.blocks[k] = s->G.blocks[k] - s->HRz.blocks[k];
  }
  s->hrz_valid = true;
  ApplyForward(cp, s->T, &s->r1);
  s->r1 -= s->rb;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    if (s->zero_offset[k] < 0) continue;
    s->r2.segment(s->zero_offset[k], cp.blocks[k].cone.dim) = -s->Rz.blocks[k].col(0);
  }
  SolveSchur(s, s->r1, s->r2, dy, &s->dxz);
  RecoverDirection(cp, s, *dy, dX, dZ);
  // Refinement against the operator itself (not the factored M): when M is ill-conditioned,
  // A(dX) drifts from rb and the equality residual stops decreasing.  Without Zero blocks the
  // operator Op(v) = A(H(A'(v))) is symmetric positive definite, so preconditioned conjugate
  // gradients with the Cholesky factor as preconditioner converge even when plain refinement
  // (which needs ||I - M^-1 Op|| < 1) diverges.  With Zero blocks: two rounds of plain refinement.
  const double target = s->rb.norm();
  const double tol = 1e-12 * std::max(1.0, target);
  // With dense coefficients one operator application costs dense products in every block, and
  // rand22d's late iterates refined misses of 1e-10..1e-9 (against an ld_floor of 3.5e-8) at
  // 1-2 CG steps each, 9% of its solve.  Blocks of order >= kLanczosMinDim pay two n^3 products
  // per application whatever the coefficients (mcp500: misses of 2-4e-12 against a tol of
  // 1e-12 and an ld_floor of 2.3e-8, refined in 6 of 28 directions).  A miss below ld_floor
  // cannot keep the solve from its tolerances (see ld_floor), so when any block is that costly
  // the whole direction is refined only above it.  Without such blocks the refinement is cheap,
  // and it is skipped only below kRefineFloorFraction ld_floor: rand22 refined 11 of its 20
  // directions, all with misses of 2e-13..4e-9 against an ld_floor of 2.3e-8 (10% of its
  // solve).  The fraction leaves a margin: at ld_floor itself control5 ends 5.8e-6 from its
  // published value (tolerance 3e-6), at 0.1 ld_floor 1.4e-6, at 0.01 where it ended before.
  const double refine_above =
      std::max(tol, (s->costly_operator ? 1.0 : kRefineFloorFraction) * s->ld_floor);
  ApplyForward(cp, *dX, &s->tmp_m);
  s->tmp_m -= s->rb;
  if (s->tmp_m.norm() > refine_above) {
    if (s->Bz.cols() == 0) {
      // Solve Op(x) = A(dX) - rb; then dy += x.
      s->pcg_r = s->tmp_m;
      s->pcg_x.setZero();
      double rz_old = 0.0;
      for (int iter = 0; iter < kPcgMaxIter; ++iter) {
        s->pcg_z = s->pcg_r;
        CholeskySolveUpper(s->M, s->pcg_z);
        const double rz = s->pcg_r.dot(s->pcg_z);
        if (!(rz > 0.0)) break;
        if (iter == 0) {
          s->pcg_p = s->pcg_z;
        } else {
          s->pcg_p = s->pcg_z + (rz / rz_old) * s->pcg_p;
        }
        rz_old = rz;
        ApplyOperator(cp, s, s->pcg_p, &s->pcg_q);
        const double pq = s->pcg_p.dot(s->pcg_q);
        if (!(pq > 0.0)) break;
        const double step = rz / pq;
        s->pcg_x += step * s->pcg_p;
        s->pcg_r -= step * s->pcg_q;
        if (s->pcg_r.norm() <= tol) break;
      }
      const double miss_before = s->tmp_m.norm();
      s->dy_before_cg = *dy;  // restored exactly: dy + x - x loses eps |x|, and |x| >> |dy| occurs
      *dy += s->pcg_x;
      RecoverDirection(cp, s, *dy, dX, dZ);
      // In the round-off regime CG can make things worse: keep the better direction.
      ApplyForward(cp, *dX, &s->tmp_m);
      s->tmp_m -= s->rb;
      double miss_double = s->tmp_m.norm();
      if (!(miss_double <= miss_before)) {
        *dy = s->dy_before_cg;
        RecoverDirection(cp, s, *dy, dX, dZ);
        miss_double = miss_before;
      }
      // Only misses that matter: relative to |rb| (the step would not remove the residual) and
      // to the tolerance (s->ld_floor, a tenth of the feasibility tolerance: a smaller miss
      // cannot keep the solve from meeting it; healthy problems with a feasible X reach that
      // round-off level and would pay for nothing).
      if (s->ld_refine && miss_double > kLdTrigger * target && miss_double > s->ld_floor) {
        if (LongDoubleNewton(cp, s, tol, miss_double, dy, dX, dZ) >= miss_double) {
          RecoverDirection(cp, s, *dy, dX, dZ);  // LongDoubleNewton left scratch in dX, dZ
        }
      }
    } else {
      for (int round = 0; round < 2; ++round) {
        if (round > 0) {
          ApplyForward(cp, *dX, &s->tmp_m);
          s->tmp_m -= s->rb;
          if (!(s->tmp_m.norm() > tol)) break;
        }
        s->r1 = s->tmp_m;
        s->tmp_nz.setZero();
        SolveSchur(s, s->r1, s->tmp_nz, &s->dy_corr, &s->dxz_corr);
        *dy += s->dy_corr;
        s->dxz += s->dxz_corr;
        RecoverDirection(cp, s, *dy, dX, dZ);
      }
    }
  }
}

namespace {

// S = L^-1 D L^-T (lower triangle used).  For UsesExplicitInverse orders: two dgemm products
// with an explicit L^-1 (formed once per factor and iterate, shared by the predictor's and the
// corrector's step) instead of two triangular solves with n right-hand sides, which at these
// orders cost 4x the products (rand22: 3.3 against 0.8 us per congruence).
void FormCongruence(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, Eigen::MatrixXd* Linv,
                    bool* linv_valid, Eigen::MatrixXd* tmp, Eigen::MatrixXd* S) {
  if (!UsesExplicitInverse(static_cast<int>(L.rows()))) {
    FormCongruenceSmall(L, D, S);
    return;
  }
  if (!*linv_valid) {
    if (!InvertLowerTriangular(L, Linv)) {
      FormCongruenceSmall(L, D, S);
      return;
    }
    *linv_valid = true;
  }
  Gemm(false, false, 1.0, *Linv, D, 0.0, tmp);
  Gemm(false, true, 1.0, *tmp, *Linv, 0.0, S);
}

double StepFromEigenvalue(double lmin) {
  if (!std::isfinite(lmin)) return 0.0;
  return lmin < 0.0 ? -1.0 / lmin : kInfStep;
}

}  // namespace

void MaxSteps(const CompiledProblem& cp, IpmState* s, const BlockMatrix& dX, const BlockMatrix& dZ,
              double cap, double* alpha_x, double* alpha_z) {
  // Pass 0 (cap > 0): a PSD block with a Cholesky factor of X + cap dX allows at least `cap`;
  // one factorization (n^3 / 3) replaces the congruence and the eigenvalue (~3 n^3).
  // Pass 1: exact steps of the vector cones and large PSD blocks; for small PSD blocks only
  // S = L^-1 D L^-T and cheap bounds on its smallest eigenvalue (Gershgorin from below, the
  // smallest diagonal entry from above), i.e. bounds lo <= step <= hi on the block's step.
  // Pass 2: the eigenvalue of a small block is computed only if its lower bound is below the
  // smallest upper bound: any other block cannot attain the minimum, so the result is the
  // same as computing every block.
  double ax = 1e30;
  double az = 1e30;
  bool any_small = false;
  auto allows_cap = [&](const Eigen::MatrixXd& V, const Eigen::MatrixXd& D, BlockScaling* sc,
                        Eigen::MatrixXd* factor) {
    if (!(cap > 0.0)) return false;
    sc->work3 = V;
    sc->work3.noalias() += cap * D;
    return CholeskyLower(sc->work3, factor);
  };
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    auto& sc = s->scaling[k];
    switch (block.cone.kind) {
      case ConeKind::PSD: {
        bool x_cap = false, z_cap = false;
        if (cap > 0.0 && UsesPairCholesky(block.cone.dim)) {  // both tests in one pass
          CholeskyLowerPair(block.cone.dim, s->X.blocks[k].data(), dX.blocks[k].data(),
                            s->Z.blocks[k].data(), dZ.blocks[k].data(), cap, nullptr, nullptr,
                            &x_cap, &z_cap, sc.small_eig.pair_work.data());
        } else {
          x_cap = allows_cap(s->X.blocks[k], dX.blocks[k], &sc, &sc.work1);
          z_cap = allows_cap(s->Z.blocks[k], dZ.blocks[k], &sc, &sc.work2);
        }
        if (x_cap) ax = std::min(ax, cap);
        if (z_cap) az = std::min(az, cap);
        if (block.cone.dim >= kEigMinDim) {
          // From a verified Lanczos estimate (lanczos.h), else from the exact eigenvalue.
          auto large_step = [&](const Eigen::MatrixXd& V, const Eigen::MatrixXd& L,
                                const Eigen::MatrixXd& D) {
            double a = 0.0;
            if (block.cone.dim >= kLanczosMinDim && VerifiedStepLanczos(V, L, D, &sc.lanczos, &a)) {
              return a;
            }
            return MaxStepPsd(L, D, &sc.work1, &sc.small_eig.eig, &sc.eigws);
          };
          if (!x_cap) ax = std::min(ax, large_step(s->X.blocks[k], sc.LX, dX.blocks[k]));
          if (!z_cap) az = std::min(az, large_step(s->Z.blocks[k], sc.LZ, dZ.blocks[k]));
        } else if (block.cone.dim > 0) {
          any_small = true;
          double lo = 0.0, hi = 0.0;
          sc.step_lo_x = sc.step_lo_z = kInfStep;  // a capped side needs no eigenvalue
          if (!x_cap) {
            FormCongruence(sc.LX, dX.blocks[k], &sc.LXinv, &sc.lxinv_valid, &sc.work3, &sc.work1);
            CongruenceBounds(sc.work1, &lo, &hi);
            sc.step_lo_x = StepFromEigenvalue(lo);
            ax = std::min(ax, StepFromEigenvalue(hi));
          }
          if (!z_cap) {
            FormCongruence(sc.LZ, dZ.blocks[k], &sc.LZinv, &sc.lzinv_valid, &sc.work3, &sc.work2);
            CongruenceBounds(sc.work2, &lo, &hi);
            sc.step_lo_z = StepFromEigenvalue(lo);
            az = std::min(az, StepFromEigenvalue(hi));
          }
        }
        break;
      }
      case ConeKind::Nonnegative:
        ax = std::min(ax, MaxStepNonnegative(s->X.blocks[k].col(0), dX.blocks[k].col(0)));
        az = std::min(az, MaxStepNonnegative(s->Z.blocks[k].col(0), dZ.blocks[k].col(0)));
        break;
      case ConeKind::SecondOrder:
        ax = std::min(ax, MaxStepSecondOrder(s->X.blocks[k].col(0), dX.blocks[k].col(0)));
        az = std::min(az, MaxStepSecondOrder(s->Z.blocks[k].col(0), dZ.blocks[k].col(0)));
        break;
      case ConeKind::Zero: break;
    }
  }
  if (any_small) {
    // Margin: a skipped block's computed eigenvalue may differ from its bound by round-off.
    constexpr double kMargin = 1.0 + 1e-9;
    const double cut_x = ax, cut_z = az;
    for (size_t k = 0; k < cp.blocks.size(); ++k) {
      const auto& block = cp.blocks[k];
      if (block.cone.kind != ConeKind::PSD || block.cone.dim >= kEigMinDim ||
          block.cone.dim == 0) {
        continue;
      }
      auto& sc = s->scaling[k];
      const bool need_x = !(sc.step_lo_x > cut_x * kMargin);
      const bool need_z = !(sc.step_lo_z > cut_z * kMargin);
      if (need_x && need_z) {  // both sides in one pass: same results, about half the time
        double lx = 0.0, lz = 0.0;
        SmallestEigenvaluesFormed(&sc.work1, &sc.work2, &sc.small_eig, &lx, &lz);
        ax = std::min(ax, StepFromEigenvalue(lx));
        az = std::min(az, StepFromEigenvalue(lz));
      } else if (need_x) {
        ax = std::min(ax, StepFromEigenvalue(SmallestEigenvalueFormed(&sc.work1, &sc.small_eig)));
      } else if (need_z) {
        az = std::min(az, StepFromEigenvalue(SmallestEigenvalueFormed(&sc.work2, &sc.small_eig)));
      }
    }
  }
  *alpha_x = ax;
  *alpha_z = az;
}

double Complementarity(const CompiledProblem& cp, const BlockMatrix& X, const BlockMatrix& Z) {
  double s = 0.0;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    if (cp.blocks[k].cone.kind == ConeKind::Zero) continue;
    s += X.blocks[k].cwiseProduct(Z.blocks[k]).sum();
  }
  return s;
}

}  // namespace certigeo::sdp::internal
