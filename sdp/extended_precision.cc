// Dense HKM predictor-corrector in 113-bit floating point; see extended_precision.h.
//
// Everything is written out by hand on std::vector storage because neither BLAS nor LAPACK
// nor Eigen's decompositions are usable with __float128.  The problem sizes this runs on are
// small (ExtendedPrecisionApplies), so clarity wins over speed here.
#include "sdp/extended_precision.h"

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace certigeo::sdp::internal {
namespace {

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Real;
constexpr bool kHaveReal = true;
#elif LDBL_MANT_DIG >= 113
typedef long double Real;
constexpr bool kHaveReal = true;
#else
typedef long double Real;  // placeholder: HaveExtendedPrecision() is false, nothing runs
constexpr bool kHaveReal = false;
#endif

// Work per iteration above which the re-solve is refused (multiplications in Real, each
// ~20-50 ns in software): about a second per iteration.
constexpr double kMaxWorkPerIteration = 4e7;

double ToDouble(Real x) { return static_cast<double>(x); }
bool IsFinite(Real x) { return x == x && x - x == x - x; }
Real Abs(Real x) { return x < 0 ? -x : x; }

// Newton's iteration from the double square root: each step doubles the correct bits
// (53 -> 106 -> 113).  Arguments outside double's range are scaled by even powers of two first
// (exact, unlike powers of ten, whose doubles are not exact squares of each other).
Real Sqrt(Real x) {
  if (!(x > 0)) return x == 0 ? Real(0) : Real(std::numeric_limits<double>::quiet_NaN());
  const Real big = static_cast<Real>(std::ldexp(1.0, 600));
  const Real half = static_cast<Real>(std::ldexp(1.0, 300));  // sqrt(big)
  Real scale = 1;
  while (x > Real(1e300)) { x /= big; scale *= half; }
  while (x < Real(1e-300)) { x *= big; scale /= half; }
  Real r = std::sqrt(ToDouble(x));
  for (int k = 0; k < 3; ++k) r = (r + x / r) / 2;
  return r * scale;
}

// One block of a block-diagonal quantity: PSD blocks store an n x n matrix (column-major),
// Nonnegative blocks a vector of length n.
struct Block {
  bool psd = true;
  int n = 0;
  std::vector<Real> v;
  Real& operator()(int i, int j) { return v[static_cast<size_t>(i) + static_cast<size_t>(n) * j]; }
  Real operator()(int i, int j) const { return v[static_cast<size_t>(i) + static_cast<size_t>(n) * j]; }
};
using Point = std::vector<Block>;

Block ZeroBlock(bool psd, int n) {
  Block b;
  b.psd = psd;
  b.n = n;
  b.v.assign(psd ? static_cast<size_t>(n) * n : static_cast<size_t>(n), Real(0));
  return b;
}

Point ZerosLike(const Point& p) {
  Point out;
  for (const Block& b : p) out.push_back(ZeroBlock(b.psd, b.n));
  return out;
}

Point Identity(const std::vector<Cone>& cones, Real scale) {
  Point out;
  for (const Cone& c : cones) {
    Block b = ZeroBlock(c.kind == ConeKind::PSD, c.dim);
    for (int i = 0; i < c.dim; ++i) (b.psd ? b(i, i) : b.v[static_cast<size_t>(i)]) = scale;
    out.push_back(std::move(b));
  }
  return out;
}

void Axpy(Real alpha, const Point& x, Point* y) {
  for (size_t k = 0; k < x.size(); ++k) {
    for (size_t i = 0; i < x[k].v.size(); ++i) (*y)[k].v[i] += alpha * x[k].v[i];
  }
}

Real Dot(const Point& a, const Point& b) {
  Real s = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    for (size_t i = 0; i < a[k].v.size(); ++i) s += a[k].v[i] * b[k].v[i];
  }
  return s;
}

void Symmetrize(Block* b) {
  if (!b->psd) return;
  for (int j = 0; j < b->n; ++j) {
    for (int i = j + 1; i < b->n; ++i) {
      const Real m = ((*b)(i, j) + (*b)(j, i)) / 2;
      (*b)(i, j) = m;
      (*b)(j, i) = m;
    }
  }
}

// PSD: the matrix product; Nonnegative: the elementwise product (the same algebra).
Block Mul(const Block& a, const Block& b) {
  Block c = ZeroBlock(a.psd, a.n);
  if (!a.psd) {
    for (size_t i = 0; i < a.v.size(); ++i) c.v[i] = a.v[i] * b.v[i];
    return c;
  }
  const int n = a.n;
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      const Real bkj = b(k, j);
      if (bkj == 0) continue;  // the coefficient matrices are sparse
      for (int i = 0; i < n; ++i) c(i, j) += a(i, k) * bkj;
    }
  }
  return c;
}

// Lower Cholesky factor (PSD) or a copy (Nonnegative); false unless positive definite.
bool Cholesky(const Block& a, Block* l) {
  *l = ZeroBlock(a.psd, a.n);
  if (!a.psd) {
    for (size_t i = 0; i < a.v.size(); ++i) {
      if (!(a.v[i] > 0)) return false;
      l->v[i] = a.v[i];
    }
    return true;
  }
  for (int j = 0; j < a.n; ++j) {
    Real d = a(j, j);
    for (int k = 0; k < j; ++k) d -= (*l)(j, k) * (*l)(j, k);
    if (!(d > 0) || !IsFinite(d)) return false;
    (*l)(j, j) = Sqrt(d);
    for (int i = j + 1; i < a.n; ++i) {
      Real s = a(i, j);
      for (int k = 0; k < j; ++k) s -= (*l)(i, k) * (*l)(j, k);
      (*l)(i, j) = s / (*l)(j, j);
    }
  }
  return true;
}

// In place: b := L^-1 b for each column of a (PSD) matrix b.
void ForwardSolveColumns(const Block& l, Block* b) {
  for (int c = 0; c < b->n; ++c) {
    for (int i = 0; i < l.n; ++i) {
      Real s = (*b)(i, c);
      for (int k = 0; k < i; ++k) s -= l(i, k) * (*b)(k, c);
      (*b)(i, c) = s / l(i, i);
    }
  }
}

Block Transpose(const Block& a) {
  Block t = a;
  for (int j = 0; j < a.n; ++j) {
    for (int i = 0; i < a.n; ++i) t(i, j) = a(j, i);
  }
  return t;
}

// The inverse from the Cholesky factor: (L L')^-1 = L^-T L^-1.
Block InverseFromCholesky(const Block& l) {
  Block inv = ZeroBlock(l.psd, l.n);
  if (!l.psd) {
    for (size_t i = 0; i < l.v.size(); ++i) inv.v[i] = Real(1) / l.v[i];
    return inv;
  }
  Block li = ZeroBlock(true, l.n);  // L^-1
  for (int i = 0; i < l.n; ++i) li(i, i) = 1;
  ForwardSolveColumns(l, &li);
  for (int j = 0; j < l.n; ++j) {
    for (int i = 0; i < l.n; ++i) {
      Real s = 0;
      for (int k = std::max(i, j); k < l.n; ++k) s += li(k, i) * li(k, j);
      inv(i, j) = s;
    }
  }
  return inv;
}

// The largest t with L L' + t D in the cone (+infinity when every t >= 0 is), to double
// accuracy: W = L^-1 D L^-T is formed in extended precision (X is ill-conditioned, D is not
// small along its tiny eigenvalues), but its smallest eigenvalue only sets a step length, so
// LAPACK-grade double precision suffices; the step taken is checked by a Cholesky factor
// (SafeStep).
double MaxStep(const Block& l, const Block& d) {
  const double unbounded = 1e300;
  if (!l.psd) {
    double t = unbounded;
    for (size_t i = 0; i < d.v.size(); ++i) {
      if (d.v[i] < 0) t = std::min(t, ToDouble(-l.v[i] / d.v[i]));
    }
    return t;
  }
  if (l.n == 0) return unbounded;
  Block w = d;  // L^-1 D L^-T
  ForwardSolveColumns(l, &w);
  w = Transpose(w);
  ForwardSolveColumns(l, &w);
  Eigen::MatrixXd wd(l.n, l.n);
  for (int j = 0; j < l.n; ++j) {
    for (int i = 0; i < l.n; ++i) wd(i, j) = ToDouble((w(i, j) + w(j, i)) / 2);
  }
  if (!wd.allFinite()) return 0.0;
  const double smallest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(wd, Eigen::EigenvaluesOnly).eigenvalues()[0];
  return smallest >= 0.0 ? unbounded : -1.0 / smallest;
}

// Dense M = L L' solves.
std::vector<Real> CholeskySolve(const Block& l, std::vector<Real> b) {
  const int n = l.n;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k) b[static_cast<size_t>(i)] -= l(i, k) * b[static_cast<size_t>(k)];
    b[static_cast<size_t>(i)] /= l(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) b[static_cast<size_t>(i)] -= l(k, i) * b[static_cast<size_t>(k)];
    b[static_cast<size_t>(i)] /= l(i, i);
  }
  return b;
}

// The problem data, grouped by block (coefficients stay double: they are the problem).
struct Coef {
  int var = 0;
  const std::vector<Entry>* entries = nullptr;
};

struct Data {
  std::vector<Cone> cones;
  std::vector<std::vector<Coef>> coefs;        // per block
  std::vector<const std::vector<Entry>*> a0;   // per block, null when A0 has none there
  std::vector<Real> c;
  int m = 0;
};

Data Group(const ConicProblem& problem) {
  Data d;
  d.cones = problem.cones;
  d.m = problem.num_vars();
  d.coefs.resize(problem.cones.size());
  d.a0.assign(problem.cones.size(), nullptr);
  for (int i = 0; i < d.m; ++i) {
    for (const BlockEntries& part : problem.A[static_cast<size_t>(i)].parts) {
      d.coefs[static_cast<size_t>(part.block)].push_back({i, &part.entries});
    }
  }
  for (const BlockEntries& part : problem.A0.parts) d.a0[static_cast<size_t>(part.block)] = &part.entries;
  for (int i = 0; i < d.m; ++i) d.c.push_back(problem.c[i]);
  return d;
}

// <A, B> for the stored triangle of a coefficient (both triangles counted).
Real Inner(const std::vector<Entry>& entries, const Block& b) {
  Real s = 0;
  for (const Entry& e : entries) {
    if (!b.psd) {
      s += e.value * b.v[static_cast<size_t>(e.row)];
    } else if (e.row == e.col) {
      s += e.value * b(e.row, e.row);
    } else {
      s += e.value * (b(e.row, e.col) + b(e.col, e.row));
    }
  }
  return s;
}

void AddEntries(const std::vector<Entry>& entries, Real alpha, Block* b) {
  for (const Entry& e : entries) {
    if (!b->psd) {
      b->v[static_cast<size_t>(e.row)] += alpha * e.value;
      continue;
    }
    (*b)(e.row, e.col) += alpha * e.value;
    if (e.row != e.col) (*b)(e.col, e.row) += alpha * e.value;
  }
}

std::vector<Real> ApplyA(const Data& d, const Point& g) {
  std::vector<Real> out(static_cast<size_t>(d.m), Real(0));
  for (size_t k = 0; k < d.coefs.size(); ++k) {
    for (const Coef& c : d.coefs[k]) out[static_cast<size_t>(c.var)] += Inner(*c.entries, g[k]);
  }
  return out;
}

// sum_i y_i A_i - A0.
Point Slack(const Data& d, const std::vector<Real>& y, const Point& shape) {
  Point z = ZerosLike(shape);
  for (size_t k = 0; k < d.coefs.size(); ++k) {
    for (const Coef& c : d.coefs[k]) AddEntries(*c.entries, y[static_cast<size_t>(c.var)], &z[k]);
    if (d.a0[k]) AddEntries(*d.a0[k], Real(-1), &z[k]);
  }
  return z;
}

// M_ij = <A_i, X A_j Z^-1>, the HKM Schur complement, symmetrized.
Block Schur(const Data& d, const Point& x, const Point& zinv) {
  Block m = ZeroBlock(true, d.m);
  for (size_t k = 0; k < d.coefs.size(); ++k) {
    for (const Coef& cj : d.coefs[k]) {
      Block aj = ZeroBlock(x[k].psd, x[k].n);
      AddEntries(*cj.entries, Real(1), &aj);
      const Block g = Mul(Mul(x[k], aj), zinv[k]);
      for (const Coef& ci : d.coefs[k]) m(ci.var, cj.var) += Inner(*ci.entries, g);
    }
  }
  Symmetrize(&m);
  return m;
}

Real Norm(const std::vector<Real>& v) {
  Real s = 0;
  for (const Real x : v) s += x * x;
  return Sqrt(s);
}

double FroNorm(const std::vector<Entry>& entries, bool psd) {
  double s = 0.0;
  for (const Entry& e : entries) s += (psd && e.row != e.col ? 2.0 : 1.0) * e.value * e.value;
  return std::sqrt(s);
}

struct Measures {
  Real gap_rel = 0, res_primal = 0, res_dual = 0;
  Real Merit() const { return std::max(gap_rel, std::max(res_primal, res_dual)); }
};

}  // namespace

bool HaveExtendedPrecision() { return kHaveReal; }

bool ExtendedPrecisionApplies(const ConicProblem& problem, std::string* why_not) {
  if (!kHaveReal) {
    *why_not = "this build has no 113-bit floating-point type";
    return false;
  }
  std::vector<double> vars_per_block(problem.cones.size(), 0.0), nnz_per_block(problem.cones.size(), 0.0);
  for (const SparseBlockMatrix& a : problem.A) {
    for (const BlockEntries& part : a.parts) {
      vars_per_block[static_cast<size_t>(part.block)] += 1.0;
      nnz_per_block[static_cast<size_t>(part.block)] += static_cast<double>(part.entries.size());
    }
  }
  const double m = problem.num_vars();
  double work = m * m * m / 3.0;
  for (size_t k = 0; k < problem.cones.size(); ++k) {
    const Cone& cone = problem.cones[k];
    const double n = cone.dim;
    if (cone.kind == ConeKind::PSD) {
      // Two products per coefficient for the Schur complement, ~80 n^3 for four step lengths.
      work += (2.0 * vars_per_block[k] + 80.0) * n * n * n;
    } else if (cone.kind == ConeKind::Nonnegative) {
      work += vars_per_block[k] * (n + nnz_per_block[k]);
    } else {
      *why_not = std::string("the extended-precision solve has no ") + ToString(cone.kind) + " cones";
      return false;
    }
  }
  if (work > kMaxWorkPerIteration) {
    *why_not = "too large for the extended-precision solve (about " +
               std::to_string(static_cast<long long>(work)) + " multiplications per iteration)";
    return false;
  }
  return true;
}

ExtendedPrecisionResult SolveExtendedPrecision(const ConicProblem& problem,
                                               const Settings& settings, double time_limit_s) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const Data d = Group(problem);
  const size_t m = static_cast<size_t>(d.m);
  ExtendedPrecisionResult out;

  // Initial point as in CSDP (Borchers 1999): X = 10 alpha I, Z = 10 beta I, y = 0.
  double total_dim = 0.0, max_ratio = 0.0, max_norm = 0.0, a0_norm2 = 0.0;
  for (const Cone& c : d.cones) total_dim += c.dim;
  std::vector<double> coef_norm2(m, 0.0);
  for (size_t k = 0; k < d.coefs.size(); ++k) {
    const bool psd = d.cones[k].kind == ConeKind::PSD;
    for (const Coef& c : d.coefs[k]) {
      const double f = FroNorm(*c.entries, psd);
      coef_norm2[static_cast<size_t>(c.var)] += f * f;
    }
    if (d.a0[k]) a0_norm2 += std::pow(FroNorm(*d.a0[k], psd), 2);
  }
  for (size_t i = 0; i < m; ++i) {
    const double norm = std::sqrt(coef_norm2[i]);
    max_ratio = std::max(max_ratio, (1.0 + std::abs(problem.c[static_cast<Eigen::Index>(i)])) / (1.0 + norm));
    max_norm = std::max(max_norm, norm);
  }
  const double a0_norm = std::sqrt(a0_norm2);
  const double alpha = std::max(total_dim, 1.0) * max_ratio;
  const double beta = (1.0 + std::max(max_norm, a0_norm)) / std::sqrt(std::max(total_dim, 1.0));
  Point x = Identity(d.cones, Real(10.0 * alpha));
  Point z = Identity(d.cones, Real(10.0 * beta));
  std::vector<Real> y(m, Real(0));

  const Real c_norm = Norm(d.c);
  Real best = Real(std::numeric_limits<double>::infinity());
  int best_iteration = 0;
  std::vector<ExtendedPrecisionPoint> all;  // every iterate, rounded to double
  auto record = [&](int it, const Measures& me) {
    ExtendedPrecisionPoint p;
    p.iteration = it;
    p.y.resize(static_cast<Eigen::Index>(m));
    for (size_t i = 0; i < m; ++i) p.y[static_cast<Eigen::Index>(i)] = ToDouble(y[i]);
    p.X = BlockMatrix::Zeros(d.cones);
    for (size_t k = 0; k < x.size(); ++k) {
      Eigen::MatrixXd& b = p.X.blocks[k];
      for (Eigen::Index j = 0; j < b.cols(); ++j) {
        for (Eigen::Index i = 0; i < b.rows(); ++i) {
          b(i, j) = x[k].psd ? ToDouble(x[k](static_cast<int>(i), static_cast<int>(j)))
                             : ToDouble(x[k].v[static_cast<size_t>(i)]);
        }
      }
    }
    p.gap_rel = ToDouble(me.gap_rel);
    p.res_primal = ToDouble(me.res_primal);
    p.res_dual = ToDouble(me.res_dual);
    out.history_y.push_back(p.y);
    all.push_back(std::move(p));
  };

  Point a0 = ZerosLike(x);  // A0 as a dense point (the loop's dual objective and dZ)
  for (size_t k = 0; k < a0.size(); ++k) {
    if (d.a0[k]) AddEntries(*d.a0[k], Real(1), &a0[k]);
  }

  out.stop_reason = "iteration limit";
  for (int it = 0;; ++it) {
    // Residuals: Rd = sum y_i A_i - A0 - Z (the slack's definition), rp = c - A(X).
    Point rd = Slack(d, y, x);
    Axpy(Real(-1), z, &rd);
    const std::vector<Real> ax = ApplyA(d, x);
    std::vector<Real> rp(m);
    Real pobj = 0;
    for (size_t i = 0; i < m; ++i) {
      rp[i] = d.c[i] - ax[i];
      pobj += d.c[i] * y[i];
    }
    const Real dobj = Dot(a0, x);
    Measures me;
    me.gap_rel = Abs(pobj - dobj) / (1 + Abs(pobj) + Abs(dobj));
    me.res_primal = Sqrt(Dot(rd, rd)) / (1 + Real(a0_norm));
    me.res_dual = Norm(rp) / (1 + c_norm);
    if (!IsFinite(me.Merit())) {
      out.stop_reason = "non-finite iterate";
      break;
    }
    record(it, me);
    if (me.Merit() < best) {
      best = me.Merit();
      best_iteration = it;
    }
    if (me.gap_rel < settings.tol_gap_rel && me.res_primal < settings.tol_feas &&
        me.res_dual < settings.tol_feas) {
      out.stop_reason = "tolerances met";
      break;
    }
    if (it >= settings.max_iter) break;
    if (it - best_iteration > 2 * settings.stall_iters) {
      out.stop_reason = "no progress";
      break;
    }
    if (time_limit_s > 0.0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > time_limit_s) {
      out.stop_reason = "time limit";
      break;
    }

    Point lx, lz, zinv;
    for (size_t k = 0; k < x.size(); ++k) {
      Block l1, l2;
      if (!Cholesky(x[k], &l1) || !Cholesky(z[k], &l2)) {
        out.stop_reason = "iterate left the cone";
        break;
      }
      lx.push_back(std::move(l1));
      zinv.push_back(InverseFromCholesky(l2));
      lz.push_back(std::move(l2));
    }
    if (lx.size() != x.size()) break;
    const Block schur = Schur(d, x, zinv);
    Block lm;
    if (!Cholesky(schur, &lm)) {
      out.stop_reason = "Schur complement not positive definite";
      break;
    }
    const Real mu = Dot(x, z) / Real(total_dim);
    Point x_rd_zinv = ZerosLike(x);
    for (size_t k = 0; k < x.size(); ++k) x_rd_zinv[k] = Mul(Mul(x[k], rd[k]), zinv[k]);

    // dZ = A'dy + Rd, dX = sigma mu Z^-1 - X - X dZ Z^-1 - corr, A(dX) = rp, hence
    // M dy = A(sigma mu Z^-1 - X Rd Z^-1 - corr) - c.
    auto direction = [&](Real sigma, const Point* corr, Point* dx, std::vector<Real>* dy,
                         Point* dz) {
      Point g = ZerosLike(x);
      Axpy(sigma * mu, zinv, &g);
      Axpy(Real(-1), x_rd_zinv, &g);
      if (corr) Axpy(Real(-1), *corr, &g);
      std::vector<Real> r = ApplyA(d, g);
      for (size_t i = 0; i < m; ++i) r[i] -= d.c[i];
      *dy = CholeskySolve(lm, r);
      *dz = Slack(d, *dy, x);
      Axpy(Real(1), a0, dz);  // Slack() subtracted A0: dZ = A'dy + Rd
      Axpy(Real(1), rd, dz);
      *dx = g;  // sigma mu Z^-1 - X Rd Z^-1 - corr ...
      for (size_t k = 0; k < x.size(); ++k) {
        // ... - X (A'dy) Z^-1 - X, since X dZ Z^-1 = X Rd Z^-1 + X (A'dy) Z^-1.
        Block ady = (*dz)[k];
        for (size_t i = 0; i < ady.v.size(); ++i) ady.v[i] -= rd[k].v[i];
        const Block t = Mul(Mul(x[k], ady), zinv[k]);
        for (size_t i = 0; i < t.v.size(); ++i) (*dx)[k].v[i] -= t.v[i] + x[k].v[i];
        Symmetrize(&(*dx)[k]);
      }
    };
    auto step = [&](const Point& l, const Point& dir) {
      double t = 1e300;
      for (size_t k = 0; k < l.size(); ++k) t = std::min(t, MaxStep(l[k], dir[k]));
      return Real(t);
    };
    // The step actually taken: shortened until every block of from + t dir has a Cholesky
    // factor, since MaxStep's eigenvalue carries double's rounding.
    auto safe_step = [&](const Point& from, const Point& dir, Real t) {
      for (int tries = 0; tries < 30; ++tries, t *= Real(0.9)) {
        bool inside = true;
        for (size_t k = 0; k < from.size() && inside; ++k) {
          Block trial = from[k], l;
          for (size_t i = 0; i < trial.v.size(); ++i) trial.v[i] += t * dir[k].v[i];
          inside = Cholesky(trial, &l);
        }
        if (inside) return t;
      }
      return Real(0);
    };

    Point dx_a, dz_a;
    std::vector<Real> dy_a;
    direction(Real(0), nullptr, &dx_a, &dy_a, &dz_a);
    const Real ap_a = std::min(Real(1), step(lx, dx_a)), ad_a = std::min(Real(1), step(lz, dz_a));
    Point x_a = x, z_a = z;
    Axpy(ap_a, dx_a, &x_a);
    Axpy(ad_a, dz_a, &z_a);
    Real sigma = Dot(x_a, z_a) / Real(total_dim) / mu;
    sigma = std::min(Real(1), sigma * sigma * sigma);  // Mehrotra's heuristic
    Point corr = ZerosLike(x);
    for (size_t k = 0; k < x.size(); ++k) corr[k] = Mul(Mul(dx_a[k], dz_a[k]), zinv[k]);

    Point dx, dz;
    std::vector<Real> dy;
    direction(sigma, &corr, &dx, &dy, &dz);
    const Real frac = Real(settings.step_fraction);
    const Real ap = safe_step(x, dx, std::min(Real(1), frac * step(lx, dx)));
    const Real ad = safe_step(z, dz, std::min(Real(1), frac * step(lz, dz)));
    if (ap == 0 && ad == 0) {
      out.stop_reason = "no step keeps the iterate inside the cone";
      break;
    }
    Axpy(ap, dx, &x);
    Axpy(ad, dz, &z);
    for (size_t i = 0; i < m; ++i) y[i] += ad * dy[i];
    for (Block& b : x) Symmetrize(&b);
    for (Block& b : z) Symmetrize(&b);
    out.iterations = it + 1;
  }
  if (all.empty()) return out;
  for (const int back : {0, 1, 2, 4, 8, 16}) {
    if (best_iteration - back < 0) break;
    out.points.push_back(all[static_cast<size_t>(best_iteration - back)]);
  }
  return out;
}

}  // namespace certigeo::sdp::internal
