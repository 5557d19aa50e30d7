#include "sdp/schur.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sdp/dense_la.h"
#include "sdp/thread_team.h"

extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const double* alpha, const double* a, const int* lda, double* b,
            const int* ldb);
}

namespace certigeo::sdp::internal {

namespace {

void AddUpper(Eigen::MatrixXd* M, int i, int j, double v) {
  if (i <= j) {
    (*M)(i, j) += v;
  } else {
    (*M)(j, i) += v;
  }
}

// G = X A Z^-1 for one coefficient matrix, using only the columns where A is nonzero.
void FormDenseProduct(const BlockCoef& coef, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Zinv,
                      Eigen::MatrixXd* XA, Eigen::MatrixXd* G) {
  const Eigen::Index n = X.rows();
  for (int col : coef.cols) XA->col(col).setZero();
  for (const auto& e : coef.full) XA->col(e.col) += e.value * X.col(e.row);
  if (static_cast<Eigen::Index>(coef.cols.size()) * 4 >= n) {
    for (Eigen::Index col = 0; col < n; ++col) {
      if (!std::binary_search(coef.cols.begin(), coef.cols.end(), static_cast<int>(col))) {
        XA->col(col).setZero();
      }
    }
    if (n >= kBlasMinDim) {
      Gemm(false, false, 1.0, *XA, Zinv, 0.0, G);
    } else {
      G->noalias() = (*XA) * Zinv;
    }
  } else {
    G->setZero();
    for (int col : coef.cols) G->noalias() += XA->col(col) * Zinv.row(col);
  }
}

double InnerFull(const BlockCoef& coef, const Eigen::MatrixXd& G) {
  double s = 0.0;
  for (const auto& e : coef.full) s += e.value * G(e.row, e.col);
  return s;
}

// Blocks of order <= kSmallPsdDim: the dense products on raw column-major arrays (no Eigen
// dispatch, no scratch zeroing of columns that are overwritten anyway).
constexpr int kSmallPsdDim = 8;

// G = (X A) Z^-1 with X A formed column by column from the entries of A (as FormDenseProduct).
template <int N>
void FormDenseProductSmallN(const BlockCoef& coef, const double* X, const double* Zinv,
                            int n_runtime, double* G) {
  const int n = N > 0 ? N : n_runtime;
  double XA[kSmallPsdDim * kSmallPsdDim];
  for (int i = 0; i < n * n; ++i) XA[i] = 0.0;
  for (const auto& e : coef.full) {
    const double v = e.value;
    const double* xc = X + e.row * n;
    double* out = XA + e.col * n;
    for (int i = 0; i < n; ++i) out[i] += v * xc[i];
  }
  for (int j = 0; j < n; ++j) {
    const double* zc = Zinv + j * n;
    double* gc = G + j * n;
    for (int i = 0; i < n; ++i) gc[i] = XA[i] * zc[0];
    for (int k = 1; k < n; ++k) {
      const double zk = zc[k];
      const double* xa = XA + k * n;
      for (int i = 0; i < n; ++i) gc[i] += xa[i] * zk;
    }
  }
}

void FormDenseProductSmall(const BlockCoef& coef, const double* X, const double* Zinv, int n,
                           double* G) {
  if (n == 4) {
    FormDenseProductSmallN<4>(coef, X, Zinv, n, G);
  } else {
    FormDenseProductSmallN<0>(coef, X, Zinv, n, G);
  }
}

// M_pq += <A_p, X A_q Z^-1> for the entrywise coefs p <= q, from the kk x n panels xa (X A_q on
// the columns of A_q) and zc (those rows of Z^-1): per pair, the sum over the entries (r, c, v)
// of A_p of v xa(:, r) . zc(:, c).  Plain loops: for odd kk (k = n, no room for padding) and
// machines without SSE2.
void SparsePairsScalar(const std::vector<BlockCoef>& coefs, size_t q, const double* xa,
                       const double* zc, int kk, Eigen::MatrixXd* M) {
  for (size_t p = 0; p <= q; ++p) {
    const BlockCoef& cp = coefs[p];
    if (cp.dense_schur) continue;
    double s = 0.0;
    for (const auto& ep : cp.full) {
      const double* u = xa + ep.row * kk;
      const double* w = zc + ep.col * kk;
      double d = 0.0;
      for (int j = 0; j < kk; ++j) d += u[j] * w[j];
      s += ep.value * d;
    }
    AddUpper(M, cp.var, coefs[q].var, s);
  }
}

// The same for even kk (k rounded up to even, the padding row of both panels zero): the
// kk-term products are accumulated lane-wise in kk / 2 two-double sums over all the entries
// of A_p and added up once at the end.  (Summing each dot in order first, then the dots, made
// a dependent chain of adds per entry; the pairs were 70% of the assembly on rand22.)  KK > 0
// fixes kk at compile time.
template <int KK>
void SparsePairs(const std::vector<BlockCoef>& coefs, size_t q, const double* xa,
                 const double* zc, int kk_runtime, Eigen::MatrixXd* M) {
#if defined(__SSE2__)
  const int kk = KK > 0 ? KK : kk_runtime;
  const int var_q = coefs[q].var;
  constexpr int kRegs = KK > 0 ? KK / 2 : 1;
  for (size_t p = 0; p <= q; ++p) {
    const BlockCoef& cp = coefs[p];
    if (cp.dense_schur) continue;
    __m128d acc[kRegs];
    for (int r = 0; r < kRegs; ++r) acc[r] = _mm_setzero_pd();
    __m128d rest = _mm_setzero_pd();  // KK = 0: the pairs past the first
    // Over the stored triangle: an entry (r, c, v) off the diagonal stands for both (r, c) and
    // (c, r), v (xa(:, r) . zc(:, c) + xa(:, c) . zc(:, r)); a diagonal one gives the same sum
    // twice, so it is weighted v / 2 (exact).  Half the entries of `full` and their overhead.
    for (const auto& ep : cp.upper) {
      const double* ur = xa + ep.row * kk;
      const double* wc = zc + ep.col * kk;
      const double* uc = xa + ep.col * kk;
      const double* wr = zc + ep.row * kk;
      const __m128d v = _mm_set1_pd(ep.row == ep.col ? 0.5 * ep.value : ep.value);
      for (int r = 0; r < kRegs; ++r) {
        const __m128d t = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(ur + 2 * r), _mm_loadu_pd(wc + 2 * r)),
                                     _mm_mul_pd(_mm_loadu_pd(uc + 2 * r), _mm_loadu_pd(wr + 2 * r)));
        acc[r] = _mm_add_pd(acc[r], _mm_mul_pd(v, t));
      }
      if constexpr (KK == 0) {
        for (int j = 2; j < kk; j += 2) {
          const __m128d t = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(ur + j), _mm_loadu_pd(wc + j)),
                                       _mm_mul_pd(_mm_loadu_pd(uc + j), _mm_loadu_pd(wr + j)));
          rest = _mm_add_pd(rest, _mm_mul_pd(v, t));
        }
      }
    }
    __m128d sum = _mm_add_pd(acc[0], rest);
    for (int r = 1; r < kRegs; ++r) sum = _mm_add_pd(sum, acc[r]);
    AddUpper(M, cp.var, var_q, _mm_cvtsd_f64(sum) + _mm_cvtsd_f64(_mm_unpackhi_pd(sum, sum)));
  }
#else
  SparsePairsScalar(coefs, q, xa, zc, KK > 0 ? KK : kk_runtime, M);
#endif
}

}  // namespace

void AddPsdSchur(const CompiledBlock& block, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Zinv,
                 Eigen::MatrixXd* M, Eigen::MatrixXd* work, Eigen::MatrixXd* work2) {
  AddPsdSchurColumns(block, X, Zinv, 0, block.coefs.size(), M, work, work2);
}

void AddPsdSchurColumns(const CompiledBlock& block, const Eigen::MatrixXd& X,
                        const Eigen::MatrixXd& Zinv, size_t q_begin, size_t q_end,
                        Eigen::MatrixXd* M, Eigen::MatrixXd* work, Eigen::MatrixXd* work2) {
  const auto& coefs = block.coefs;
  const size_t nc = coefs.size();
  for (size_t q = q_begin; q < q_end; ++q) {
    const BlockCoef& cq = coefs[q];
    if (cq.dense_schur && X.rows() <= kSmallPsdDim) {
      const int n = static_cast<int>(X.rows());
      double* G = work2->data();
      FormDenseProductSmall(cq, X.data(), Zinv.data(), n, G);
      double* Md = M->data();
      const Eigen::Index ld = M->rows();
      for (size_t p = 0; p < nc; ++p) {
        if (coefs[p].dense_schur && p > q) continue;  // that pair is formed at p
        double v = 0.0;
        for (const auto& e : coefs[p].full) v += e.value * G[e.row + e.col * n];
        const int a = coefs[p].var, b = cq.var;
        if (a <= b) {
          Md[a + b * ld] += v;
        } else {
          Md[b + a * ld] += v;
        }
      }
    } else if (cq.dense_schur) {
      FormDenseProduct(cq, X, Zinv, work, work2);
      for (size_t p = 0; p < nc; ++p) {
        if (coefs[p].dense_schur && p > q) continue;  // that pair is formed at p
        AddUpper(M, coefs[p].var, cq.var, InnerFull(coefs[p], *work2));
      }
    } else {
      // (X A_q Zinv)(a, b) = sum_j XA(j, a) Zc(j, b) over the k distinct columns c_j of A_q,
      // with XA(j, a) = (X A_q)(a, c_j) and Zc(j, b) = Zinv(c_j, b); then
      // M_pq = sum_{(a,b,v) in A_p} v XA(:, a) . Zc(:, b): k flops per entry of A_p instead of
      // nnz(A_q).  Both panels are stored with leading dimension kk (k rounded up to even, the
      // padding row zero) in the n x n scratch buffers, so every column is a contiguous
      // kk-vector of 16-byte pairs.  Raw arrays: at these sizes (k <= 2 nnz, often 2-6)
      // Eigen's dynamic-size dot costs more in dispatch than in flops.
      const int n = static_cast<int>(X.rows());
      const int k = static_cast<int>(cq.cols.size());
      const int kk = (k & 1) && k < n ? k + 1 : k;  // the buffers hold n x n
      double* xa = work->data();
      double* zc = work2->data();
      std::fill(xa, xa + static_cast<std::ptrdiff_t>(kk) * n, 0.0);
      for (size_t t = 0; t < cq.full.size(); ++t) {
        const auto& e = cq.full[t];
        const double* xcol = X.data() + static_cast<std::ptrdiff_t>(e.row) * n;  // X symmetric
        double* out = xa + cq.col_slot[t];
        for (int a = 0; a < n; ++a) out[a * kk] += e.value * xcol[a];
      }
      for (int j = 0; j < k; ++j) {
        const double* zcol = Zinv.data() + static_cast<std::ptrdiff_t>(cq.cols[j]) * n;
        for (int b = 0; b < n; ++b) zc[j + b * kk] = zcol[b];
      }
      if (kk != k) {
        for (int b = 0; b < n; ++b) zc[k + b * kk] = 0.0;
      }
      switch (kk & 1 ? -1 : kk) {
        case -1: SparsePairsScalar(coefs, q, xa, zc, kk, M); break;
        case 2: SparsePairs<2>(coefs, q, xa, zc, kk, M); break;
        case 4: SparsePairs<4>(coefs, q, xa, zc, kk, M); break;
        case 6: SparsePairs<6>(coefs, q, xa, zc, kk, M); break;
        case 8: SparsePairs<8>(coefs, q, xa, zc, kk, M); break;
        default: SparsePairs<0>(coefs, q, xa, zc, kk, M); break;
      }
    }
  }
}

void AddPsdSchurFactored(const CompiledBlock& block, const Eigen::MatrixXd& LX,
                         const Eigen::MatrixXd& R, Eigen::MatrixXd* M, Eigen::MatrixXd* u,
                         Eigen::MatrixXd* b, Eigen::MatrixXd* s) {
  const int n = static_cast<int>(LX.rows());
  const int nc = static_cast<int>(block.coefs.size());
  const int nn = n * n;
  // Both factors are triangular: two dtrmm over all coefs at once take half the flops of
  // dense products and no per-coef call.  The coefs are stacked vertically, [A_1; ..; A_nc]
  // ((n nc) x n, A_q(i, j) at i + n q + n nc j), so the right product with LX is one call (it
  // acts on rows, whatever their order), and the same memory read as an n x (nc n) matrix
  // (column q + nc j = column j of A_q LX) takes the left product with R in one call too.
  double* w = u->data();
  const double* a = block.stacked_coefs.data();
  std::copy(a, a + static_cast<Eigen::Index>(nn) * nc, w);
  TrmmLower(false, n * nc, n, LX.data(), n, w, n * nc);  // A_q LX
  TrmmLower(true, n, nc * n, R.data(), n, w, n);         // R A_q LX, same layout
  // vec(B_q) as column q of an n^2 x nc matrix for the rank-k update.
  double* bv = b->data();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index q = 0; q < nc; ++q) {
      const double* from = w + q * n + j * n * nc;
      std::copy(from, from + n, bv + q * nn + j * n);
    }
  }
  const int ldm = static_cast<int>(M->rows());
  if (block.coef_vars_leading) {
    SyrkUpperTrans(nc, nn, 1.0, b->data(), nn, 1.0, M->data(), ldm);
    return;
  }
  SyrkUpperTrans(nc, nn, 1.0, b->data(), nn, 0.0, s->data(), nc);
  for (int q = 0; q < nc; ++q) {
    for (int p = 0; p <= q; ++p) AddUpper(M, block.coefs[p].var, block.coefs[q].var, (*s)(p, q));
  }
}

namespace {

// M(offset[t]) += scale * sub(p, q) over the pairs p <= q, in the order of schur_offset.
void ScatterUpper(const CompiledBlock& block, const Eigen::MatrixXd& sub, double scale,
                  Eigen::MatrixXd* M) {
  const Eigen::Index nc = static_cast<Eigen::Index>(block.coefs.size());
  double* Md = M->data();
  const long* off = block.schur_offset.data();
  for (Eigen::Index q = 0; q < nc; ++q) {
    const double* col = sub.data() + q * sub.rows();
    for (Eigen::Index p = 0; p <= q; ++p) Md[*off++] += scale * col[p];
  }
}

}  // namespace

void AddSocSchur(const CompiledBlock& block, const Eigen::VectorXd& u, double inv_eta2,
                 Eigen::MatrixXd* M, Eigen::VectorXd* g) {
  // B'W^-2 B = (2 g g' - B'JB) / eta^2 with g = B'u: a rank-one term and a constant.
  const Eigen::Index nc = static_cast<Eigen::Index>(block.coefs.size());
  const Eigen::Index n = block.dense_coefs.rows();
  const double* B = block.dense_coefs.data();
  const double* ud = u.data();
  double* gd = g->data();
  for (Eigen::Index j = 0; j < nc; ++j) {
    const double* bc = B + j * n;
    double v = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) v += bc[i] * ud[i];
    gd[j] = v;
  }
  double* Md = M->data();
  const long* off = block.schur_offset.data();
  const double* bjb = block.soc_bjb.data();
  for (Eigen::Index q = 0; q < nc; ++q) {
    const double gq = 2.0 * gd[q];
    const double* col = bjb + q * nc;
    for (Eigen::Index p = 0; p <= q; ++p) Md[*off++] += inv_eta2 * (gq * gd[p] - col[p]);
  }
}

void AddDiagonalSchur(const CompiledBlock& block, const Eigen::VectorXd& h, Eigen::MatrixXd* M,
                      Eigen::MatrixXd* sub, Eigen::MatrixXd* tmp) {
  if (block.diag_row_start.empty()) {
    tmp->noalias() = h.asDiagonal() * block.dense_coefs;
    sub->noalias() = block.dense_coefs.transpose() * (*tmp);
  } else {
    // sub(p, q) = sum_r B(r, p) (h_r B(r, q)) over the rows where both are nonzero, each term
    // formed as the dense product forms it; only the upper triangle (p <= q) is read below.
    sub->setZero();
    const auto& entries = block.diag_row_entries;
    const int rows = static_cast<int>(block.diag_row_start.size()) - 1;
    for (int r = 0; r < rows; ++r) {
      const int begin = block.diag_row_start[static_cast<size_t>(r)];
      const int end = block.diag_row_start[static_cast<size_t>(r) + 1];
      const double hr = h[r];
      for (int b = begin; b < end; ++b) {
        const auto [q, vq] = entries[static_cast<size_t>(b)];
        const double hv = hr * vq;
        for (int a = begin; a <= b; ++a) {  // coef indices increase along a row: p <= q
          const auto [p, vp] = entries[static_cast<size_t>(a)];
          (*sub)(p, q) += vp * hv;
        }
      }
    }
  }
  ScatterUpper(block, *sub, 1.0, M);
}

namespace {

// sum_{k<n} a[k] b[k] with eight partial sums combined pairwise, in a fixed order: the same
// bits on every machine, and eight independent chains for the pipeline.
inline double Dot8(const double* a, const double* b, int n) {
  double t[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int k = 0;
#if defined(__SSE2__)
  // Lane l of accumulator j holds partial sum 2 j + l; SSE2 multiplies and adds round exactly
  // as the scalar operations do (no FMA), so this is the scalar order, two lanes at a time.
  __m128d t01 = _mm_setzero_pd(), t23 = _mm_setzero_pd();
  __m128d t45 = _mm_setzero_pd(), t67 = _mm_setzero_pd();
  for (; k + 8 <= n; k += 8) {
    t01 = _mm_add_pd(t01, _mm_mul_pd(_mm_loadu_pd(a + k), _mm_loadu_pd(b + k)));
    t23 = _mm_add_pd(t23, _mm_mul_pd(_mm_loadu_pd(a + k + 2), _mm_loadu_pd(b + k + 2)));
    t45 = _mm_add_pd(t45, _mm_mul_pd(_mm_loadu_pd(a + k + 4), _mm_loadu_pd(b + k + 4)));
    t67 = _mm_add_pd(t67, _mm_mul_pd(_mm_loadu_pd(a + k + 6), _mm_loadu_pd(b + k + 6)));
  }
  _mm_storeu_pd(t, t01);
  _mm_storeu_pd(t + 2, t23);
  _mm_storeu_pd(t + 4, t45);
  _mm_storeu_pd(t + 6, t67);
#else
  for (; k + 8 <= n; k += 8) {
    for (int q = 0; q < 8; ++q) t[q] += a[k + q] * b[k + q];
  }
#endif
  for (; k < n; ++k) t[0] += a[k] * b[k];
  return ((t[0] + t[1]) + (t[2] + t[3])) + ((t[4] + t[5]) + (t[6] + t[7]));
}

// y[0..n) -= a x[0..n), two entries per SSE2 operation (the same rounding as scalar code).
inline void SubtractScaled(double a, const double* x, int n, double* y) {
  int i = 0;
#if defined(__SSE2__)
  const __m128d va = _mm_set1_pd(a);
  for (; i + 2 <= n; i += 2) {
    _mm_storeu_pd(y + i, _mm_sub_pd(_mm_loadu_pd(y + i), _mm_mul_pd(va, _mm_loadu_pd(x + i))));
  }
#endif
  for (; i < n; ++i) y[i] -= a * x[i];
}

// y = (y - a x) - b w over [0, n): two rank-one updates in one pass, each entry rounded exactly
// as by two SubtractScaled calls in turn.
inline void SubtractScaled2(double a, const double* x, double b, const double* w, int n,
                            double* y) {
  int i = 0;
#if defined(__SSE2__)
  const __m128d va = _mm_set1_pd(a), vb = _mm_set1_pd(b);
  for (; i + 2 <= n; i += 2) {
    const __m128d t = _mm_sub_pd(_mm_loadu_pd(y + i), _mm_mul_pd(va, _mm_loadu_pd(x + i)));
    _mm_storeu_pd(y + i, _mm_sub_pd(t, _mm_mul_pd(vb, _mm_loadu_pd(w + i))));
  }
#endif
  for (; i < n; ++i) y[i] = (y[i] - a * x[i]) - b * w[i];
}

// x[0..n) /= d (IEEE division rounds the same in SSE2 and scalar code).
inline void Divide(double d, int n, double* x) {
  int i = 0;
#if defined(__SSE2__)
  const __m128d vd = _mm_set1_pd(d);
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(x + i, _mm_div_pd(_mm_loadu_pd(x + i), vd));
#endif
  for (; i < n; ++i) x[i] /= d;
}

// Upper Cholesky U'U = A in place (column-major, order n, leading dimension n), computed as
// L = U' in the lower triangle by right-looking rank-one updates, whose inner loops run down
// contiguous columns (two updates fused per pass over the trailing matrix).  The factor is left
// in the lower triangle only; CholeskySolveUpperOwn reads it there.
bool CholeskyUpperOwn(double* a, int n) {
  const auto col = [a, n](int j) { return a + static_cast<long>(j) * n; };
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) col(j)[i] = col(i)[j];
  }
  // Finishes column k (all earlier updates applied): L(k,k) and the entries below it.
  const auto finish = [&](int k) {
    double* lk = col(k);
    const double d = lk[k];
    if (!(d > 0.0)) return false;
    lk[k] = std::sqrt(d);
    Divide(lk[k], n - k - 1, lk + k + 1);
    return true;
  };
  int k = 0;
  for (; k + 1 < n; k += 2) {
    if (!finish(k)) return false;
    const double* lk = col(k);
    SubtractScaled(lk[k + 1], lk + k + 1, n - k - 1, col(k + 1) + k + 1);
    if (!finish(k + 1)) return false;
    const double* lk1 = col(k + 1);
    for (int j = k + 2; j < n; ++j) {
      SubtractScaled2(lk[j], lk + j, lk1[j], lk1 + j, n - j, col(j) + j);
    }
  }
  return k == n || finish(k);
}

// (L L') x = b in place for the factor of CholeskyUpperOwn: L z = b by column axpys, then
// L' x = z by column dot products (both along contiguous columns of L).
void CholeskySolveUpperOwn(const double* l, int n, double* b) {
  for (int k = 0; k < n; ++k) {
    const double* lk = l + static_cast<long>(k) * n;
    b[k] /= lk[k];
    SubtractScaled(b[k], lk + k + 1, n - k - 1, b + k + 1);
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* li = l + static_cast<long>(i) * n;
    b[i] = (b[i] - Dot8(li + i + 1, b + i + 1, n - i - 1)) / li[i];
  }
}

// Panel width of the parallel factorization: the trailing updates are dgemm / dsyrk calls
// with this inner dimension, and each panel's diagonal block is factored by one thread.
constexpr int kParallelCholeskyPanel = 192;

// One panel step of the right-looking blocked factorization U'U = A (upper, column-major,
// leading dimension n): with U11 the factor of the panel's diagonal block (rows and columns
// [k, k + b)), U12 = U11^-T A12 for the r columns to its right, then A22 -= U12' U12.
struct PanelStep {
  double* a = nullptr;
  int n = 0, k = 0, b = 0, r = 0;
};

// Columns [c0, c1) of part t: the triangular solve costs the same per column.
void SolvePanelPart(void* context, int t, int parts) {
  const auto& p = *static_cast<const PanelStep*>(context);
  const int c0 = static_cast<int>(EvenPartBegin(p.r, t, parts));
  const int c1 = static_cast<int>(EvenPartBegin(p.r, t + 1, parts));
  if (c1 <= c0) return;
  const char side = 'L', uplo = 'U', trans = 'T', diag = 'N';
  const int w = c1 - c0;
  const double one = 1.0;
  const double* u11 = p.a + p.k + static_cast<long>(p.k) * p.n;
  double* u12 = p.a + p.k + static_cast<long>(p.k + p.b + c0) * p.n;
  dtrsm_(&side, &uplo, &trans, &diag, &p.b, &w, &one, u11, &p.n, u12, &p.n);
}

// The update of trailing columns [c0, c1) touches their upper part, rows [0, c1): about
// c1^2 - c0^2 work, so the split points sit at r sqrt(t / parts).
void UpdateTrailingPart(void* context, int t, int parts) {
  const auto& p = *static_cast<const PanelStep*>(context);
  const int c0 = static_cast<int>(TriangularPartBegin(p.r, t, parts));
  const int c1 = static_cast<int>(TriangularPartBegin(p.r, t + 1, parts));
  if (c1 <= c0) return;
  const int w = c1 - c0;
  const double* u12 = p.a + p.k + static_cast<long>(p.k + p.b) * p.n;  // b x r, lda n
  double* a22 = p.a + (p.k + p.b) + static_cast<long>(p.k + p.b) * p.n;
  const double* u12_part = u12 + static_cast<long>(c0) * p.n;
  if (c0 > 0) {
    Gemm(true, false, c0, w, p.b, -1.0, u12, p.n, u12_part, p.n, 1.0,
         a22 + static_cast<long>(c0) * p.n, p.n);
  }
  SyrkUpperTrans(w, p.b, -1.0, u12_part, p.n, 1.0, a22 + c0 + static_cast<long>(c0) * p.n, p.n);
}

// dpotrf's result (U in the upper triangle, the strict lower triangle untouched), computed
// panel by panel with the triangular solves and trailing updates split over the team.
bool CholeskyUpperParallel(double* a, int n, ThreadTeam* team) {
  const char uplo = 'U';
  for (int k = 0; k < n; k += kParallelCholeskyPanel) {
    PanelStep p;
    p.a = a;
    p.n = n;
    p.k = k;
    p.b = std::min(kParallelCholeskyPanel, n - k);
    p.r = n - k - p.b;
    int info = 0;
    dpotrf_(&uplo, &p.b, a + k + static_cast<long>(k) * n, &n, &info);
    if (info != 0) return false;
    if (p.r == 0) break;
    team->Run(SolvePanelPart, &p);
    team->Run(UpdateTrailingPart, &p);
  }
  return true;
}

}  // namespace

bool CholeskyUpper(Eigen::MatrixXd* A, ThreadTeam* team) {
  const int n = static_cast<int>(A->rows());
  if (n == 0) return true;
  if (n < kSchurLapackMinDim) return CholeskyUpperOwn(A->data(), n);
  if (team && team->size() > 1 && n >= kParallelCholeskyMinDim) {
    return CholeskyUpperParallel(A->data(), n, team);
  }
  int info = 0;
  const char uplo = 'U';
  dpotrf_(&uplo, &n, A->data(), &n, &info);
  return info == 0;
}

void CholeskySolveUpper(const Eigen::MatrixXd& U, Eigen::Ref<Eigen::MatrixXd> b) {
  const int n = static_cast<int>(U.rows());
  if (n == 0) return;
  const int nrhs = static_cast<int>(b.cols());
  const int ldb = static_cast<int>(b.outerStride());
  if (n < kSchurLapackMinDim) {
    for (int j = 0; j < nrhs; ++j) {
      CholeskySolveUpperOwn(U.data(), n, b.data() + static_cast<long>(j) * ldb);
    }
    return;
  }
  int info = 0;
  const char uplo = 'U';
  dpotrs_(&uplo, &n, &nrhs, U.data(), &n, b.data(), &ldb, &info);
}

}  // namespace certigeo::sdp::internal
