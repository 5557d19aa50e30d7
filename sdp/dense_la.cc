#include "sdp/dense_la.h"

#include "sdp/thread_team.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sdp/blas.h"

extern "C" {
void openblas_set_num_threads(int num_threads) __attribute__((weak));
int blas_thread_shutdown_(void) __attribute__((weak));
char* openblas_get_corename(void) __attribute__((weak));
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc);
void dtrmm_(const char* side, const char* uplo, const char* transa, const char* diag,
            const int* m, const int* n, const double* alpha, const double* a, const int* lda,
            double* b, const int* ldb);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrtri_(const char* uplo, const char* diag, const int* n, double* a, const int* lda,
             int* info);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dsygst_(const int* itype, const char* uplo, const int* n, double* a, const int* lda,
             const double* b, const int* ldb, int* info);
void dsyev_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
            double* work, const int* lwork, int* info);
void dsyevr_(const char* jobz, const char* range, const char* uplo, const int* n, double* a,
             const int* lda, const double* vl, const double* vu, const int* il, const int* iu,
             const double* abstol, int* m, double* w, double* z, const int* ldz, int* isuppz,
             double* work, const int* lwork, int* iwork, const int* liwork, int* info);
}

namespace certigeo::sdp::internal {

void ConfigureBlasThreads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("OPENBLAS_NUM_THREADS") || std::getenv("OMP_NUM_THREADS")) return;
    // Weak: present only when the LAPACK provider is OpenBLAS (Debian's alternatives).
    if (openblas_set_num_threads) openblas_set_num_threads(1);
    // OpenBLAS starts its worker threads when it is loaded, and each one spins (sched_yield)
    // for ~2^28 cycles before it sleeps: ~0.1 s of a core per process (perf, `bench sdp`),
    // taken from the branch and bound's other worker on a 2-core machine.  Single-threaded
    // calls never wake them, so stop them; OpenBLAS starts them again by itself if a caller
    // raises the thread count later (the same path it takes after fork()).
    if (openblas_set_num_threads && blas_thread_shutdown_) blas_thread_shutdown_();
  });
}


void Gemm(bool trans_a, bool trans_b, double alpha, const Eigen::MatrixXd& A,
          const Eigen::MatrixXd& B, double beta, Eigen::MatrixXd* C) {
  const int m = static_cast<int>(C->rows());
  const int lda = std::max<int>(1, static_cast<int>(A.rows()));
  const int ldb = std::max<int>(1, static_cast<int>(B.rows()));
  Gemm(trans_a, trans_b, m, static_cast<int>(C->cols()),
       static_cast<int>(trans_a ? A.rows() : A.cols()), alpha, A.data(), lda, B.data(), ldb, beta,
       C->data(), std::max(1, m));
}

namespace {

thread_local ThreadTeam* t_gemm_team = nullptr;

// One part of a split product: the columns [j0, j1) of C, from the same columns of op(B).
struct GemmSplit {
  bool trans_a = false, trans_b = false;
  int m = 0, n = 0, k = 0, lda = 0, ldb = 0, ldc = 0;
  double alpha = 0.0, beta = 0.0;
  const double* A = nullptr;
  const double* B = nullptr;
  double* C = nullptr;
};

void GemmColumns(const GemmSplit& g, int j0, int j1) {
  int w = j1 - j0;
  if (w <= 0) return;
  const char ta = g.trans_a ? 'T' : 'N';
  const char tb = g.trans_b ? 'T' : 'N';
  // Column j of op(B) is column j of B, or row j of B when transposed.
  const double* b = g.trans_b ? g.B + j0 : g.B + static_cast<long>(j0) * g.ldb;
  double* c = g.C + static_cast<long>(j0) * g.ldc;
  dgemm_(&ta, &tb, &g.m, &w, &g.k, &g.alpha, g.A, &g.lda, b, &g.ldb, &g.beta, c, &g.ldc);
}

void GemmPart(void* context, int t, int parts) {
  const auto& g = *static_cast<const GemmSplit*>(context);
  GemmColumns(g, static_cast<int>(EvenPartBegin(g.n, t, parts)),
              static_cast<int>(EvenPartBegin(g.n, t + 1, parts)));
}

}  // namespace

ScopedGemmTeam::ScopedGemmTeam(ThreadTeam* team) : previous_(t_gemm_team) { t_gemm_team = team; }
ScopedGemmTeam::~ScopedGemmTeam() { t_gemm_team = previous_; }

void Gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* A, int lda,
          const double* B, int ldb, double beta, double* C, int ldc) {
  if (m == 0 || n == 0) return;
  ThreadTeam* team = t_gemm_team;
  if (team && team->size() > 1 && !team->Busy() && n >= 2 * team->size() &&
      static_cast<double>(m) * n * k >= kTeamGemmMinFlops) {
    GemmSplit g{trans_a, trans_b, m, n, k, lda, ldb, ldc, alpha, beta, A, B, C};
    team->Run(GemmPart, &g);
    return;
  }
  const char ta = trans_a ? 'T' : 'N';
  const char tb = trans_b ? 'T' : 'N';
  dgemm_(&ta, &tb, &m, &n, &k, &alpha, A, &lda, B, &ldb, &beta, C, &ldc);
}

void Gemv(bool trans_a, int m, int n, double alpha, const double* A, int lda, const double* x,
          double beta, double* y) {
  if (m == 0 || n == 0) return;
  const char ta = trans_a ? 'T' : 'N';
  const int inc = 1;
  dgemv_(&ta, &m, &n, &alpha, A, &lda, x, &inc, &beta, y, &inc);
}

void TrmmLower(bool left, int m, int n, const double* L, int ldl, double* B, int ldb) {
  const char side = left ? 'L' : 'R', uplo = 'L', trans = 'N', diag = 'N';
  const double one = 1.0;
  dtrmm_(&side, &uplo, &trans, &diag, &m, &n, &one, L, &ldl, B, &ldb);
}

void SyrkUpperTrans(int n, int k, double alpha, const double* A, int lda, double beta, double* C,
                    int ldc) {
  if (n == 0) return;
  const char uplo = 'U', trans = 'T';
  dsyrk_(&uplo, &trans, &n, &k, &alpha, A, &lda, &beta, C, &ldc);
}

bool CholeskyLowerLapack(const Eigen::MatrixXd& A, Eigen::MatrixXd* L) {
  *L = A;
  const int n = static_cast<int>(A.rows());
  if (n == 0) return true;
  int info = 0;
  const char uplo = 'L';
  dpotrf_(&uplo, &n, L->data(), &n, &info);
  if (info != 0) return false;
  L->triangularView<Eigen::StrictlyUpper>().setZero();
  return true;
}

bool InverseFromCholeskyLower(const Eigen::MatrixXd& L, Eigen::MatrixXd* Zinv) {
  *Zinv = L;
  const int n = static_cast<int>(L.rows());
  if (n == 0) return true;
  int info = 0;
  const char uplo = 'L';
  dpotri_(&uplo, &n, Zinv->data(), &n, &info);
  if (info != 0) return false;
  double* a = Zinv->data();
  for (int j = 1; j < n; ++j) {
    for (int i = 0; i < j; ++i) a[i + static_cast<long>(j) * n] = a[j + static_cast<long>(i) * n];
  }
  return true;
}

bool InvertLowerTriangular(const Eigen::MatrixXd& L, Eigen::MatrixXd* Linv) {
  *Linv = L;
  const int n = static_cast<int>(L.rows());
  if (n == 0) return true;
  int info = 0;
  dtrtri_("L", "N", &n, Linv->data(), &n, &info);
  return info == 0;
}

bool SymmetricEigenvalues(const Eigen::MatrixXd& A, Eigen::VectorXd* w) {
  const int n = static_cast<int>(A.rows());
  w->resize(n);
  if (n == 0) return true;
  Eigen::MatrixXd a = A;
  const char jobz = 'N', uplo = 'L';
  int info = 0, lwork = -1;
  double query = 0.0;
  dsyev_(&jobz, &uplo, &n, a.data(), &n, w->data(), &query, &lwork, &info);
  if (info != 0) return false;
  lwork = std::max(1, static_cast<int>(query));
  std::vector<double> work(static_cast<size_t>(lwork));
  dsyev_(&jobz, &uplo, &n, a.data(), &n, w->data(), work.data(), &lwork, &info);
  return info == 0;
}

bool SturmBracketSquaring(int n, const double* d, double* e, SturmBracket* bracket) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  double tnorm = 0.0, lo = kInf, hi = kInf, emax2 = 0.0;
  bool finite = true;  // std::min and std::max would pass over a NaN
  for (int i = 0; i < n; ++i) {
    finite = finite && std::isfinite(d[i]) && (i + 1 == n || std::isfinite(e[i]));
    const double el = i > 0 ? std::abs(e[i - 1]) : 0.0;
    const double er = i + 1 < n ? std::abs(e[i]) : 0.0;
    lo = std::min(lo, d[i] - el - er);  // Gershgorin
    hi = std::min(hi, d[i]);            // lambda_min <= every diagonal entry
    tnorm = std::max(tnorm, std::abs(d[i]) + el + er);
  }
  for (int i = 0; i + 1 < n; ++i) {
    e[i] *= e[i];
    emax2 = std::max(emax2, e[i]);
  }
  if (!finite || !std::isfinite(tnorm)) return false;
  const double pivmin = std::numeric_limits<double>::min() * std::max(1.0, emax2);
  const double fudge = 2.0 * kEps * tnorm + 2.0 * pivmin;
  bracket->lo = lo - fudge;
  bracket->hi = hi + fudge;
  bracket->pivmin = pivmin;
  bracket->abstol = kEps * tnorm + pivmin;
  return true;
}

double SmallestTridiagonalEigenvalue(int n, const double* d, double* e) {
  if (n <= 0) return std::numeric_limits<double>::infinity();
  SturmBracket bracket;
  if (!SturmBracketSquaring(n, d, e, &bracket)) return std::numeric_limits<double>::quiet_NaN();
  if (n == 1) return d[0];
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double* e2 = e;
  const double pivmin = bracket.pivmin, abstol = bracket.abstol;
  double lo = bracket.lo, hi = bracket.hi;
  constexpr int kShifts = 8;
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double tol = 4.0 * kEps * std::max(std::abs(lo), std::abs(hi)) + abstol;
    if (hi - lo <= tol) break;
    double x[kShifts], q[kShifts];
    int count[kShifts];
    const double h = (hi - lo) / (kShifts + 1);
    for (int j = 0; j < kShifts; ++j) {
      x[j] = lo + (j + 1) * h;
      q[j] = d[0] - x[j];
      if (std::abs(q[j]) < pivmin) q[j] = -pivmin;
      count[j] = q[j] <= 0.0 ? 1 : 0;
    }
#if defined(__SSE2__)
    {
      // The scalar loop below, two shifts per register: the same operations on each lane.
      static_assert(kShifts % 2 == 0, "two shifts per SSE2 register");
      constexpr int kRegs = kShifts / 2;
      const __m128d neg_piv = _mm_set1_pd(-pivmin), piv = _mm_set1_pd(pivmin);
      const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd();
      __m128d xr[kRegs], qr[kRegs];
      __m128i cr[kRegs];
      for (int r = 0; r < kRegs; ++r) {
        xr[r] = _mm_loadu_pd(x + 2 * r);
        qr[r] = _mm_loadu_pd(q + 2 * r);
        cr[r] = _mm_setzero_si128();
      }
      for (int i = 1; i < n; ++i) {
        const __m128d di = _mm_set1_pd(d[i]), ei = _mm_set1_pd(e2[i - 1]);
        for (int r = 0; r < kRegs; ++r) {
          const __m128d v = _mm_sub_pd(_mm_sub_pd(di, xr[r]), _mm_div_pd(ei, qr[r]));
          const __m128d small = _mm_cmplt_pd(_mm_andnot_pd(sign, v), piv);
          qr[r] = _mm_or_pd(_mm_and_pd(small, neg_piv), _mm_andnot_pd(small, v));
          // A true comparison is all ones, i.e. -1 as a 64-bit integer.
          cr[r] = _mm_sub_epi64(cr[r], _mm_castpd_si128(_mm_cmple_pd(qr[r], zero)));
        }
      }
      alignas(16) long long c[kShifts];
      for (int r = 0; r < kRegs; ++r) _mm_store_si128(reinterpret_cast<__m128i*>(c + 2 * r), cr[r]);
      for (int j = 0; j < kShifts; ++j) count[j] += static_cast<int>(c[j]);
    }
#else
    for (int i = 1; i < n; ++i) {
      for (int j = 0; j < kShifts; ++j) {
        const double v = d[i] - x[j] - e2[i - 1] / q[j];
        q[j] = std::abs(v) < pivmin ? -pivmin : v;
        if (q[j] <= 0.0) ++count[j];
      }
    }
#endif
    // The counts increase with the shift: lambda_min lies between the last shift with no
    // eigenvalue below it and the first with one.
    double new_lo = lo, new_hi = hi;
    for (int j = kShifts - 1; j >= 0; --j) {
      if (count[j] >= 1) {
        new_hi = x[j];
      } else {
        new_lo = x[j];
        break;
      }
    }
    if (!(new_lo > lo || new_hi < hi)) break;  // the shifts no longer separate (round-off)
    lo = new_lo;
    hi = new_hi;
  }
  return 0.5 * (lo + hi);
}

double SmallestSymmetricEigenvalue(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (!A.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  if (n == 1) return A(0, 0);
  const Eigen::Tridiagonalization<Eigen::MatrixXd> tri(A);
  const Eigen::VectorXd d = tri.diagonal();
  Eigen::VectorXd e = tri.subDiagonal();
  return SmallestTridiagonalEigenvalue(static_cast<int>(n), d.data(), e.data());
}

void EigWorkspace::Allocate(int order) {
  n = order;
  w.assign(static_cast<size_t>(std::max(1, n)), 0.0);
  if (n == 0) return;

  // Workspace query for dsyevr (eigenvalues only, one index).
  const char jobz = 'N', range = 'I', uplo = 'L';
  const int il = 1, iu = 1, ldz = 1, query = -1;
  const double vl = 0.0, vu = 0.0, abstol = 0.0;
  double a_dummy = 0.0, z_dummy = 0.0, work_size = 0.0;
  int found = 0, isuppz[2] = {0, 0}, iwork_size = 0, info = 0;
  dsyevr_(&jobz, &range, &uplo, &n, &a_dummy, &n, &vl, &vu, &il, &iu, &abstol, &found, w.data(),
          &z_dummy, &ldz, isuppz, &work_size, &query, &iwork_size, &query, &info);
  const int lwork = std::max({26 * n, static_cast<int>(work_size), 1});
  const int liwork = std::max({10 * n, iwork_size, 1});
  work.assign(static_cast<size_t>(lwork), 0.0);
  iwork.assign(static_cast<size_t>(liwork), 0);
}

bool SmallestEigenvalueCongruence(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                                  Eigen::MatrixXd* S, EigWorkspace* ws, double* lmin) {
  const int n = static_cast<int>(D.rows());
  *S = D;
  int info = 0;
  const int itype = 1;
  const char uplo = 'L';
  dsygst_(&itype, &uplo, &n, S->data(), &n, L.data(), &n, &info);  // S = L^-1 D L^-T (lower)
  if (info != 0) return false;
  const char jobz = 'N', range = 'I';
  const int il = 1, iu = 1, ldz = 1;
  const int lwork = static_cast<int>(ws->work.size());
  const int liwork = static_cast<int>(ws->iwork.size());
  const double vl = 0.0, vu = 0.0, abstol = 0.0;
  double z_dummy = 0.0;
  int found = 0, isuppz[2] = {0, 0};
  dsyevr_(&jobz, &range, &uplo, &n, S->data(), &n, &vl, &vu, &il, &iu, &abstol, &found,
          ws->w.data(), &z_dummy, &ldz, isuppz, ws->work.data(), &lwork, ws->iwork.data(),
          &liwork, &info);
  if (info != 0 || found < 1) return false;
  *lmin = ws->w[0];
  return true;
}

}  // namespace certigeo::sdp::internal

namespace certigeo::sdp {

std::string BlasCoreName() {
  if (!openblas_get_corename) return "";
  const char* name = openblas_get_corename();
  return name ? name : "";
}

std::vector<std::string> RunnableOpenBlasCores() {
  std::vector<std::string> cores;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) cores.push_back("Haswell");
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl")) {
    cores.push_back("SkylakeX");
  }
#endif
  return cores;
}

std::string SuggestedOpenBlasCore() {
  if (std::getenv("OPENBLAS_CORETYPE")) return "";
  if (BlasCoreName() != "Prescott") return "";
  const std::vector<std::string> cores = RunnableOpenBlasCores();
  return cores.empty() ? "" : cores.back();
}

}  // namespace certigeo::sdp
