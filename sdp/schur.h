// certigeo::sdp (internal) — Schur complement assembly, M = sum_k A_k' H_k A_k, and its
// Cholesky factorization (LAPACK, so large Schur systems run on the optimized BLAS).
//
// Only the upper triangle of M is written and read.
#pragma once

#include <Eigen/Core>

#include "sdp/compiled_problem.h"

namespace certigeo::sdp::internal {

class ThreadTeam;  // sdp/thread_team.h

/// Adds the HKM contribution of a PSD block: M_ij += <A_i, X A_j Z^-1>.
/// `work` is n x n scratch.
void AddPsdSchur(const CompiledBlock& block, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Zinv,
                 Eigen::MatrixXd* M, Eigen::MatrixXd* work, Eigen::MatrixXd* work2);

/// The part of AddPsdSchur that belongs to coefs [q_begin, q_end): every pair (p, q) of coefs
/// is formed exactly once, by one of its two members, and written to M(var_p, var_q) (upper
/// triangle).  So disjoint ranges may run on different threads (each with its own scratch), and
/// any split adds the same bits to M as AddPsdSchur.  `work` and `work2` hold at least kk x n
/// doubles each, kk = the most distinct columns of a coef in the range rounded up to even (n for
/// a coef with dense_schur, at most n in any case): an n x n matrix always does.
void AddPsdSchurColumns(const CompiledBlock& block, const Eigen::MatrixXd& X,
                        const Eigen::MatrixXd& Zinv, size_t q_begin, size_t q_end,
                        Eigen::MatrixXd* M, Eigen::MatrixXd* work, Eigen::MatrixXd* work2);

/// The same term for a block with factored_schur, from the factors X = LX LX' and
/// Z^-1 = R' R (R = LZ^-1): M_pq += <B_p, B_q> with B_q = R A_q LX, since
/// <A_p, X A_q Z^-1> = tr(LX' A_p R' R A_q LX).  One dgemm for R [A_1 .. A_nc], one per coef
/// for the right factor and one dsyrk: at dense coefficients these run at BLAS-3 speed where the
/// per-entry loops gather every operand.  `u` is n x (n nc), `b` n^2 x nc and `s` nc x nc
/// scratch (`s` unused when block.coef_vars_leading).
void AddPsdSchurFactored(const CompiledBlock& block, const Eigen::MatrixXd& LX,
                         const Eigen::MatrixXd& R, Eigen::MatrixXd* M, Eigen::MatrixXd* u,
                         Eigen::MatrixXd* b, Eigen::MatrixXd* s);

/// Adds B'W^-2 B for a second-order cone block, B = block.dense_coefs, with the NT scaling
/// given by W^-2 = (2 u u' - J) * inv_eta2.  `g` is scratch of length coefs.size().
void AddSocSchur(const CompiledBlock& block, const Eigen::VectorXd& u, double inv_eta2,
                 Eigen::MatrixXd* M, Eigen::VectorXd* g);

/// Adds B' diag(h) B for a Nonnegative block.
void AddDiagonalSchur(const CompiledBlock& block, const Eigen::VectorXd& h, Eigen::MatrixXd* M,
                      Eigen::MatrixXd* sub, Eigen::MatrixXd* tmp);

/// Schur matrices of lower order are factored and solved by our own loops, not LAPACK: OpenBLAS
/// picks its kernels by CPU at run time, so dpotrf's round-off differs between machines, and
/// the ill-posed SDPLIB hinf solves (m = 13..91) ended differently on different machines.  Own
/// loops give the same bits on every x86-64 machine.
constexpr int kSchurLapackMinDim = 128;
/// Schur matrices from this order are factored by the thread team when the solve has one.
constexpr int kParallelCholeskyMinDim = 1000;

/// In-place Cholesky of the symmetric A given by its upper triangle: LAPACK dpotrf's U in the
/// upper triangle from order kSchurLapackMinDim; below it, own loops that leave L = U' in the
/// lower triangle instead.  Either way only CholeskySolveUpper reads the result.  False if not
/// positive definite.
/// With a team of two or more threads, orders from kParallelCholeskyMinDim are factored panel
/// by panel with the work of each panel split over the team (same result as dpotrf up to
/// round-off: another blocking).
bool CholeskyUpper(Eigen::MatrixXd* A, ThreadTeam* team = nullptr);
/// Solves (U'U) x = b in place for a factor from CholeskyUpper; b may have several columns.
void CholeskySolveUpper(const Eigen::MatrixXd& U, Eigen::Ref<Eigen::MatrixXd> b);

}  // namespace certigeo::sdp::internal
