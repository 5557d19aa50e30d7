// certigeo::sdp (internal) — thin wrappers over BLAS/LAPACK for the dense kernels of large PSD
// blocks.  Eigen is compiled without AVX here (see docs/benchmarks.md), while OpenBLAS picks
// its AVX-512 kernels at run time, so blocks of order >= kBlasMinDim go through these; small
// blocks stay on Eigen, whose call overhead is lower.
//
// All matrices are column-major Eigen::MatrixXd with leading dimension rows().
#pragma once

#include <vector>

#include <Eigen/Core>

namespace certigeo::sdp::internal {

/// Orders from which blocks use BLAS/LAPACK (measured on rand22, qap5, control2, theta1,
/// mcp250; below them Eigen's lower call overhead wins).
constexpr int kBlasMinDim = 20;   // dgemm products
constexpr int kCholMinDim = 40;   // dpotrf / dpotri
constexpr int kEigMinDim = 40;    // dsygst + dsyevr step lengths

/// Makes the BLAS run single-threaded, once per process, unless the user chose a thread count
/// (OPENBLAS_NUM_THREADS / OMP_NUM_THREADS), and stops OpenBLAS's then idle worker threads.
/// The solver's blocks are small and the branch and bound parallelizes over nodes; a threaded
/// BLAS on top oversubscribes the cores, and OpenBLAS workers spinning on a loaded machine made
/// control5 20x slower (0.9 s -> 18 s).
void ConfigureBlasThreads();

class ThreadTeam;

/// While one of these lives on a thread, Gemm calls from that thread with at least
/// kTeamGemmMinFlops multiply-adds split the columns of C over `team` (each part one
/// single-threaded dgemm), unless the team is already running a task.  The solver sets it for
/// the duration of Solve() when it has a team.  nullptr: no splitting.
class ScopedGemmTeam {
 public:
  explicit ScopedGemmTeam(ThreadTeam* team);
  ~ScopedGemmTeam();
  ScopedGemmTeam(const ScopedGemmTeam&) = delete;
  ScopedGemmTeam& operator=(const ScopedGemmTeam&) = delete;

 private:
  ThreadTeam* previous_;
};
/// m n k from which a product is split (about 2 ms of one core's dgemm).
constexpr double kTeamGemmMinFlops = 300.0 * 300.0 * 300.0;

/// C = alpha op(A) op(B) + beta C (dgemm); C must already have the right shape.
void Gemm(bool trans_a, bool trans_b, double alpha, const Eigen::MatrixXd& A,
          const Eigen::MatrixXd& B, double beta, Eigen::MatrixXd* C);

/// The same on raw column-major arrays: C (m x n, leading dimension ldc) = alpha op(A) op(B) +
/// beta C, for products of sub-blocks of larger matrices.
void Gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* A, int lda,
          const double* B, int ldb, double beta, double* C, int ldc);

/// y = alpha op(A) x + beta y for A m x n with leading dimension lda (dgemv).
void Gemv(bool trans_a, int m, int n, double alpha, const double* A, int lda, const double* x,
          double beta, double* y);

/// B (m x n, leading dimension ldb) = L B (left) or B L (right) for the lower triangular L
/// (order m or n, leading dimension ldl; its strict upper part is not read), in place (dtrmm).
void TrmmLower(bool left, int m, int n, const double* L, int ldl, double* B, int ldb);

/// Upper triangle of C (n x n, leading dimension ldc) = alpha A' A + beta C for A k x n (dsyrk).
void SyrkUpperTrans(int n, int k, double alpha, const double* A, int lda, double beta, double* C,
                    int ldc);

/// Lower Cholesky factor of the symmetric A into *L (dpotrf); the strict upper part of *L is
/// zeroed.  False if A is not numerically positive definite.
bool CholeskyLowerLapack(const Eigen::MatrixXd& A, Eigen::MatrixXd* L);

/// Zinv = (L L')^-1 from a lower Cholesky factor (dpotri), both triangles filled.
bool InverseFromCholeskyLower(const Eigen::MatrixXd& L, Eigen::MatrixXd* Zinv);

/// Linv = L^-1 for a lower triangular L (dtrtri); the strict upper part of L must be zero, and
/// stays zero in Linv.  False if L is singular.
bool InvertLowerTriangular(const Eigen::MatrixXd& L, Eigen::MatrixXd* Linv);

/// All eigenvalues of the symmetric A (lower triangle read), ascending, by LAPACK dsyev
/// (Householder tridiagonalization + QR, the algorithm of Eigen's SelfAdjointEigenSolver, but
/// blocked: 4x faster at order 500).  Allocates; for the certificate, not the iteration loop.
/// False if LAPACK reports a failure.
bool SymmetricEigenvalues(const Eigen::MatrixXd& A, Eigen::VectorXd* w);

/// The starting bracket lo < lambda_min <= hi of a symmetric tridiagonal matrix (diagonal d,
/// subdiagonal e, n - 1 entries) for Sturm-count iterations, as LAPACK's dstebz sets it up:
/// Gershgorin below, the smallest diagonal entry above, both widened by the round-off of the
/// counts; with dstebz's pivot floor and absolute tolerance eps ||T|| + pivmin.  Overwrites e
/// with its squares, which the counts use.  False when an entry is not finite.
struct SturmBracket {
  double lo = 0.0, hi = 0.0, pivmin = 0.0, abstol = 0.0;
};
bool SturmBracketSquaring(int n, const double* d, double* e, SturmBracket* bracket);

/// Smallest eigenvalue of the symmetric tridiagonal matrix with diagonal d and subdiagonal e
/// (n - 1 entries, overwritten by their squares), by bisection on Sturm counts (the guarded
/// LDL' pivot recurrence of LAPACK's dstebz) to the tolerance 4 eps |lambda| + eps ||T||.
/// Eight shifts per sweep, whose recurrences are independent: a sweep costs about what one
/// shift costs (the recurrence is a chain of divisions), and shrinks the bracket 9x.  Unlike
/// a Newton or Laguerre iteration it does not slow down when lambda_min sits in a cluster of
/// eigenvalues, as at the rank-deficient optimum of an SDP (rand22's X: 17 eigenvalues within
/// 1e-8 of zero, 49 Laguerre sweeps).  NaN when the entries are not finite.
double SmallestTridiagonalEigenvalue(int n, const double* d, double* e);

/// Smallest eigenvalue of the symmetric A (lower triangle read): Householder
/// tridiagonalization (Eigen) and SmallestTridiagonalEigenvalue.  The backward error of the
/// eigenvalues of SymmetricEigenvalues, at a fraction of its cost when only lambda_min is
/// needed (a 22 x 22 certificate block: ~7 against 13-15 us).  NaN when A is not finite.
double SmallestSymmetricEigenvalue(const Eigen::MatrixXd& A);

/// Workspace of SmallestEigenvalueCongruence, sized once for order n.
struct EigWorkspace {
  int n = 0;
  std::vector<double> work;
  std::vector<int> iwork;
  std::vector<double> w;
  void Allocate(int order);
};

/// Smallest eigenvalue of L^-1 D L^-T (dsygst + dsyevr for eigenvalue 1 only).  S is n x n
/// scratch and is overwritten.  False if LAPACK reports a failure.
bool SmallestEigenvalueCongruence(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                                  Eigen::MatrixXd* S, EigWorkspace* ws, double* lmin);

}  // namespace certigeo::sdp::internal
