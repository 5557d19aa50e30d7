#include "sdp/eigen_pair.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sdp/cones.h"
#include "sdp/dense_la.h"

namespace certigeo::sdp::internal {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxSweeps = 200;

// The control of the safeguarded Laguerre iteration on p(x) = det(T - x I) from below the
// spectrum, one eigenvalue problem per object.  For a polynomial with only real roots,
// Laguerre started left of the smallest root increases monotonically to it, cubically near it
// (Newton converges only linearly, rate 1 - 1/n, while x is far from the spectrum: ~2x the
// work at n = 20-40).  The signs of the LDL' pivots (Sturm count, guarded as in LAPACK's
// dstebz) keep a bracket [lo, hi]; a step leaving it is replaced by bisection.  The sweeps
// themselves (the pivot recurrence at x()) are the callers': one lane or two at a time.
class LaguerreLane {
 public:
  LaguerreLane(int n, const SturmBracket& bracket)
      : n_(static_cast<double>(n)), abstol_(bracket.abstol), lo_(bracket.lo), hi_(bracket.hi),
        x_(bracket.lo) {}

  double x() const { return x_; }
  double Midpoint() const { return 0.5 * (lo_ + hi_); }

  // Before a sweep: true, with the eigenvalue in *lambda, when the bracket has closed.
  bool Closed(double* lambda) {
    tol_ = 4.0 * kEps * std::max(std::abs(lo_), std::abs(hi_)) + abstol_;
    if (!(hi_ - lo_ <= tol_)) return false;
    *lambda = Midpoint();
    return true;
  }

  // After the sweep at x(): `below` = some pivot <= 0 (x is at or above lambda_min); g and h
  // = (log|p|)' and (log|p|)'' at x.  True, with the eigenvalue in *lambda, when done.
  bool Advance(bool below, double g, double h, double* lambda) {
    if (below) {
      hi_ = std::min(hi_, x_);
    } else {
      lo_ = std::max(lo_, x_);
    }
    double next = Midpoint();
    if (!below && g < 0.0) {
      // Laguerre: x += n / (|g| + sqrt((n-1)(n H - g^2))) with H = g^2 - p''/p = -h.
      const double disc = std::max(0.0, (n_ - 1.0) * (-n_ * h - g * g));
      const double step = n_ / (std::sqrt(disc) - g);
      if (step <= tol_) {
        *lambda = x_ + step;
        return true;
      }
      if (x_ + step < hi_) {
        next = x_ + step;
      } else if (!probed_) {
        // Laguerre from below never passes the smallest root, yet this step reaches hi (an
        // upper bound on it): the root sits at hi within rounding.  Bisection would crawl to it
        // from lo, one halving per sweep (up to 30 sweeps on rand22); a probe just below hi
        // closes the bracket in one.  Once: if the root is lower after all, bisect as before.
        next = hi_ - 0.5 * tol_;
        probed_ = true;
      }
    }
    if (next <= lo_ || next >= hi_) {
      *lambda = Midpoint();
      return true;
    }
    x_ = next;
    return false;
  }

 private:
  double n_, abstol_, lo_, hi_, x_;
  double tol_ = 0.0;
  bool probed_ = false;
};

// The pivot recurrence q_i = d_i - x - e_i^2 / q_{i-1} at x, with q_i' and q_i'', hence g and
// h.  The pair version below performs these operations in this order on each lane.
void LaguerreSweep(int n, const double* d, const double* e2, double x, double pivmin, bool* below,
                   double* g_out, double* h_out) {
  int count = 0;
  double q = d[0] - x, dq = -1.0, ddq = 0.0;
  if (std::abs(q) < pivmin) q = -pivmin;
  if (q <= 0.0) ++count;
  double inv = 1.0 / q;
  double g = dq * inv;
  double h = -g * g;
  for (int i = 1; i < n; ++i) {
    const double r = e2[i - 1] * inv;  // e^2 / q
    const double r2 = r * inv;         // e^2 / q^2
    ddq = r2 * (ddq - 2.0 * dq * dq * inv);
    dq = -1.0 + r2 * dq;
    q = d[i] - r - x;
    if (std::abs(q) < pivmin) q = -pivmin;
    if (q <= 0.0) ++count;
    inv = 1.0 / q;
    const double t = dq * inv;
    g += t;
    h += ddq * inv - t * t;
  }
  *below = count >= 1;
  *g_out = g;
  *h_out = h;
}

// SmallestEigenvalueTridiagonal after its bracket set-up (e2 = squared subdiagonal).
double LaguerreFromBracket(int n, const double* d, const double* e2, const SturmBracket& bracket) {
  LaguerreLane lane(n, bracket);
  double lambda = 0.0;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    if (lane.Closed(&lambda)) return lambda;
    bool below = false;
    double g = 0.0, h = 0.0;
    LaguerreSweep(n, d, e2, lane.x(), bracket.pivmin, &below, &g, &h);
    if (lane.Advance(below, g, h, &lambda)) return lambda;
  }
  return lane.Midpoint();
}

constexpr int kPairMaxOrder = 64;  // stack buffers of the packed Laguerre sweep

// Two doubles, one per lane, and the lane-wise operations the pair kernels use: SSE2 registers
// where available, otherwise a plain pair with the same IEEE operations.
#if defined(__SSE2__)
using Lanes = __m128d;
using Mask = __m128d;
Lanes Load(const double* p) { return _mm_loadu_pd(p); }
void Store(double* p, Lanes v) { _mm_storeu_pd(p, v); }
Lanes Set(double lane0, double lane1) { return _mm_set_pd(lane1, lane0); }
Lanes Splat(double x) { return _mm_set1_pd(x); }
Lanes Add(Lanes a, Lanes b) { return _mm_add_pd(a, b); }
Lanes Sub(Lanes a, Lanes b) { return _mm_sub_pd(a, b); }
Lanes Mul(Lanes a, Lanes b) { return _mm_mul_pd(a, b); }
Lanes Div(Lanes a, Lanes b) { return _mm_div_pd(a, b); }
Lanes Sqrt(Lanes a) { return _mm_sqrt_pd(a); }
Lanes Neg(Lanes a) { return _mm_xor_pd(a, _mm_set1_pd(-0.0)); }
Lanes Abs(Lanes a) { return _mm_andnot_pd(_mm_set1_pd(-0.0), a); }
Mask Less(Lanes a, Lanes b) { return _mm_cmplt_pd(a, b); }
Mask LessEq(Lanes a, Lanes b) { return _mm_cmple_pd(a, b); }
Mask Greater(Lanes a, Lanes b) { return _mm_cmpgt_pd(a, b); }
Mask GreaterEq(Lanes a, Lanes b) { return _mm_cmpge_pd(a, b); }
Mask Or(Mask a, Mask b) { return _mm_or_pd(a, b); }
bool Lane(Mask m, int k) { return ((_mm_movemask_pd(m) >> k) & 1) != 0; }
Lanes Select(Mask m, Lanes a, Lanes b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
#else
struct Lanes {
  double v[2];
};
struct Mask {
  bool m[2];
};
template <class F>
Lanes Map(Lanes a, Lanes b, F f) {
  return {{f(a.v[0], b.v[0]), f(a.v[1], b.v[1])}};
}
template <class F>
Mask Compare(Lanes a, Lanes b, F f) {
  return {{f(a.v[0], b.v[0]), f(a.v[1], b.v[1])}};
}
Lanes Load(const double* p) { return {{p[0], p[1]}}; }
void Store(double* p, Lanes v) {
  p[0] = v.v[0];
  p[1] = v.v[1];
}
Lanes Set(double lane0, double lane1) { return {{lane0, lane1}}; }
Lanes Splat(double x) { return {{x, x}}; }
Lanes Add(Lanes a, Lanes b) { return Map(a, b, [](double x, double y) { return x + y; }); }
Lanes Sub(Lanes a, Lanes b) { return Map(a, b, [](double x, double y) { return x - y; }); }
Lanes Mul(Lanes a, Lanes b) { return Map(a, b, [](double x, double y) { return x * y; }); }
Lanes Div(Lanes a, Lanes b) { return Map(a, b, [](double x, double y) { return x / y; }); }
Lanes Sqrt(Lanes a) { return {{std::sqrt(a.v[0]), std::sqrt(a.v[1])}}; }
Lanes Neg(Lanes a) { return {{-a.v[0], -a.v[1]}}; }
Lanes Abs(Lanes a) { return {{std::abs(a.v[0]), std::abs(a.v[1])}}; }
Mask Less(Lanes a, Lanes b) { return Compare(a, b, [](double x, double y) { return x < y; }); }
Mask LessEq(Lanes a, Lanes b) { return Compare(a, b, [](double x, double y) { return x <= y; }); }
Mask Greater(Lanes a, Lanes b) { return Compare(a, b, [](double x, double y) { return x > y; }); }
Mask GreaterEq(Lanes a, Lanes b) { return Compare(a, b, [](double x, double y) { return x >= y; }); }
Mask Or(Mask a, Mask b) { return {{a.m[0] || b.m[0], a.m[1] || b.m[1]}}; }
bool Lane(Mask m, int k) { return m.m[k]; }
Lanes Select(Mask m, Lanes a, Lanes b) { return {{m.m[0] ? a.v[0] : b.v[0], m.m[1] ? a.v[1] : b.v[1]}}; }
#endif

// The lower triangles of A0 + cap D0 and A1 + cap D1 (D0, D1 may be null) side by side, A(r, c)
// of both at a[2 n c + 2 r] (lane 0) and the next double (lane 1): the layout of the two-lane
// kernels below.
void InterleaveLower(int n, const double* A0, const double* D0, const double* A1,
                     const double* D1, double cap, double* a) {
  for (int c = 0; c < n; ++c) {
    for (int r = c; r < n; ++r) {
      const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(c) * n + r;
      double* out = a + 2 * k;
      out[0] = D0 ? A0[k] + cap * D0[k] : A0[k];
      out[1] = D1 ? A1[k] + cap * D1[k] : A1[k];
    }
  }
}

}  // namespace

double SmallestEigenvalueTridiagonal(int n, const double* d, double* e) {
  if (n == 0) return kInfStep;
  SturmBracket bracket;
  if (!SturmBracketSquaring(n, d, e, &bracket)) return std::numeric_limits<double>::quiet_NaN();
  return LaguerreFromBracket(n, d, e, bracket);
}

void SmallestEigenvalueTridiagonalPair(int n, const double* d0, double* e0, const double* d1,
                                       double* e1, double* l0, double* l1) {
  if (n == 0) {
    *l0 = *l1 = kInfStep;
    return;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SturmBracket b0, b1;
  const bool ok0 = SturmBracketSquaring(n, d0, e0, &b0);
  const bool ok1 = SturmBracketSquaring(n, d1, e1, &b1);
  if (!ok0 || !ok1 || n > kPairMaxOrder) {
    *l0 = ok0 ? LaguerreFromBracket(n, d0, e0, b0) : kNaN;
    *l1 = ok1 ? LaguerreFromBracket(n, d1, e1, b1) : kNaN;
    return;
  }
  // LaguerreSweep on both lanes, d and e^2 interleaved: the same operations on each lane.  The
  // sweeps are a chain of divisions, so two lanes cost about what one does.
  double dp[2 * kPairMaxOrder], ep[2 * kPairMaxOrder];
  for (int i = 0; i < n; ++i) {
    dp[2 * i] = d0[i];
    dp[2 * i + 1] = d1[i];
    if (i + 1 < n) {
      ep[2 * i] = e0[i];
      ep[2 * i + 1] = e1[i];
    }
  }
  const Lanes piv = Set(b0.pivmin, b1.pivmin), neg_piv = Set(-b0.pivmin, -b1.pivmin);
  const Lanes one = Splat(1.0), minus_one = Splat(-1.0), two = Splat(2.0), zero = Splat(0.0);
  LaguerreLane lane0(n, b0), lane1(n, b1);
  bool done0 = false, done1 = false;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    done0 = done0 || lane0.Closed(l0);
    done1 = done1 || lane1.Closed(l1);
    if (done0 && done1) return;
    // A finished lane keeps its last x: its results are not read.
    const Lanes x = Set(lane0.x(), lane1.x());
    Lanes q = Sub(Load(dp), x), dq = minus_one, ddq = zero;
    q = Select(Less(Abs(q), piv), neg_piv, q);
    Mask below = LessEq(q, zero);
    Lanes inv = Div(one, q);
    Lanes g = Mul(dq, inv);
    Lanes h = Mul(Neg(g), g);
    for (int i = 1; i < n; ++i) {
      const Lanes r = Mul(Load(ep + 2 * (i - 1)), inv);
      const Lanes r2 = Mul(r, inv);
      ddq = Mul(r2, Sub(ddq, Mul(Mul(Mul(two, dq), dq), inv)));
      dq = Add(minus_one, Mul(r2, dq));
      q = Sub(Sub(Load(dp + 2 * i), r), x);
      q = Select(Less(Abs(q), piv), neg_piv, q);
      below = Or(below, LessEq(q, zero));
      inv = Div(one, q);
      const Lanes t = Mul(dq, inv);
      g = Add(g, t);
      h = Add(h, Sub(Mul(ddq, inv), Mul(t, t)));
    }
    double gs[2], hs[2];
    Store(gs, g);
    Store(hs, h);
    done0 = done0 || lane0.Advance(Lane(below, 0), gs[0], hs[0], l0);
    done1 = done1 || lane1.Advance(Lane(below, 1), gs[1], hs[1], l1);
    if (done0 && done1) return;
  }
  if (!done0) *l0 = lane0.Midpoint();
  if (!done1) *l1 = lane1.Midpoint();
}

void TridiagonalizePair(int n, const double* A0, const double* A1, double* d0, double* e0,
                        double* d1, double* e1, double* work) {
  if (n <= 0) return;
  double* a = work;
  double* w = work + 2 * static_cast<std::ptrdiff_t>(n) * n;
  const std::ptrdiff_t ld = 2 * static_cast<std::ptrdiff_t>(n);
  auto at = [ld](int r, int c) { return ld * c + 2 * r; };
  InterleaveLower(n, A0, nullptr, A1, nullptr, 0.0, a);
  const Lanes zero = Splat(0.0), one = Splat(1.0);
  const Lanes tiny = Splat(std::numeric_limits<double>::min());
  for (int i = 0; i + 1 < n; ++i) {
    const int m = n - i - 1;  // the reflection acts on rows and columns i + 1 .. n - 1
    double* v = a + at(i + 1, i);
    // Householder vector of column i below the diagonal, as Eigen's makeHouseholder: v = [1;
    // x / (alpha - beta)], tau = (beta - alpha) / beta, beta = -sign(alpha) ||(alpha, x)||.
    const Lanes alpha = Load(v);
    Lanes xn0 = zero, xn1 = zero;
    int t = 1;
    for (; t + 1 < m; t += 2) {
      const Lanes u0 = Load(v + 2 * t), u1 = Load(v + 2 * t + 2);
      xn0 = Add(xn0, Mul(u0, u0));
      xn1 = Add(xn1, Mul(u1, u1));
    }
    if (t < m) {
      const Lanes u0 = Load(v + 2 * t);
      xn0 = Add(xn0, Mul(u0, u0));
    }
    const Lanes xnorm2 = Add(xn0, xn1);
    const Mask reflect = Greater(xnorm2, tiny);  // else H = I: tau = 0, beta = alpha
    const Lanes norm = Sqrt(Add(Mul(alpha, alpha), xnorm2));
    const Lanes beta = Select(GreaterEq(alpha, zero), Neg(norm), norm);
    const Lanes tau = Select(reflect, Div(Sub(beta, alpha), Select(reflect, beta, one)), zero);
    const Lanes scal = Select(reflect, Div(one, Select(reflect, Sub(alpha, beta), one)), zero);
    for (t = 1; t < m; ++t) Store(v + 2 * t, Mul(Load(v + 2 * t), scal));
    Store(v, one);
    double dd[2], ee[2];
    Store(dd, Load(a + at(i, i)));
    Store(ee, Select(reflect, beta, alpha));
    d0[i] = dd[0];
    d1[i] = dd[1];
    e0[i] = ee[0];
    e1[i] = ee[1];
    // w = tau B v for the trailing block B (lower triangle: each entry below the diagonal
    // serves its row and its column), then w += (-tau / 2)(w'v) v and B -= v w' + w v'.
    double* B = a + at(i + 1, i + 1);
    for (int c = 0; c < m; ++c) Store(w + 2 * c, zero);
    for (int c = 0; c < m; ++c) {
      const double* col = B + c * ld;
      const Lanes vc = Load(v + 2 * c);
      Lanes acc0 = Mul(Load(col + 2 * c), vc), acc1 = zero;
      int r = c + 1;
      for (; r + 1 < m; r += 2) {
        const Lanes b0 = Load(col + 2 * r), b1 = Load(col + 2 * r + 2);
        Store(w + 2 * r, Add(Load(w + 2 * r), Mul(b0, vc)));
        Store(w + 2 * r + 2, Add(Load(w + 2 * r + 2), Mul(b1, vc)));
        acc0 = Add(acc0, Mul(b0, Load(v + 2 * r)));
        acc1 = Add(acc1, Mul(b1, Load(v + 2 * r + 2)));
      }
      if (r < m) {
        const Lanes b0 = Load(col + 2 * r);
        Store(w + 2 * r, Add(Load(w + 2 * r), Mul(b0, vc)));
        acc0 = Add(acc0, Mul(b0, Load(v + 2 * r)));
      }
      Store(w + 2 * c, Add(Load(w + 2 * c), Add(acc0, acc1)));
    }
    Lanes wv = zero;
    for (int c = 0; c < m; ++c) {
      const Lanes wc = Mul(Load(w + 2 * c), tau);
      Store(w + 2 * c, wc);
      wv = Add(wv, Mul(wc, Load(v + 2 * c)));
    }
    const Lanes shift = Mul(Mul(Splat(-0.5), tau), wv);
    for (int c = 0; c < m; ++c) Store(w + 2 * c, Add(Load(w + 2 * c), Mul(shift, Load(v + 2 * c))));
    for (int c = 0; c < m; ++c) {
      double* col = B + c * ld;
      const Lanes wc = Load(w + 2 * c), vc = Load(v + 2 * c);
      for (int r = c; r < m; ++r) {
        const Lanes upd = Add(Mul(Load(v + 2 * r), wc), Mul(Load(w + 2 * r), vc));
        Store(col + 2 * r, Sub(Load(col + 2 * r), upd));
      }
    }
  }
  d0[n - 1] = a[at(n - 1, n - 1)];
  d1[n - 1] = a[at(n - 1, n - 1) + 1];
}

void CholeskyLowerPair(int n, const double* A0, const double* D0, const double* A1,
                       const double* D1, double cap, double* L0, double* L1, bool* ok0, bool* ok1,
                       double* work) {
  const std::ptrdiff_t ld = 2 * static_cast<std::ptrdiff_t>(n);
  auto at = [ld](int r, int c) { return ld * c + 2 * r; };
  double* a = work;
  InterleaveLower(n, A0, D0, A1, D1, cap, a);
  const Lanes zero = Splat(0.0), one = Splat(1.0);
  bool good0 = true, good1 = true;
  for (int j = 0; j < n && (good0 || good1); ++j) {
    const Lanes d = Load(a + at(j, j));
    const Mask positive = Greater(d, zero);  // false for NaN
    good0 = good0 && Lane(positive, 0);
    good1 = good1 && Lane(positive, 1);
    // A failed lane goes on with pivot 1 (no sqrt of a negative); its numbers are never read.
    const Lanes l = Sqrt(Select(positive, d, one));
    Store(a + at(j, j), l);
    const Lanes inv = Div(one, l);
    for (int i = j + 1; i < n; ++i) Store(a + at(i, j), Mul(Load(a + at(i, j)), inv));
    for (int k = j + 1; k < n; ++k) {
      const Lanes lkj = Load(a + at(k, j));
      double* col = a + at(0, k);
      const double* lj = a + at(0, j);
      for (int i = k; i < n; ++i) {
        Store(col + 2 * i, Sub(Load(col + 2 * i), Mul(Load(lj + 2 * i), lkj)));
      }
    }
  }
  *ok0 = good0;
  *ok1 = good1;
  double* out[2] = {good0 ? L0 : nullptr, good1 ? L1 : nullptr};
  for (int lane = 0; lane < 2; ++lane) {
    double* L = out[lane];
    if (!L) continue;
    for (int c = 0; c < n; ++c) {
      for (int r = 0; r < c; ++r) L[static_cast<std::ptrdiff_t>(c) * n + r] = 0.0;
      for (int r = c; r < n; ++r) L[static_cast<std::ptrdiff_t>(c) * n + r] = a[at(r, c) + lane];
    }
  }
}

}  // namespace certigeo::sdp::internal
