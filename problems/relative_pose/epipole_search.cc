#include "problems/relative_pose/epipole_search.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "bnb/thread_pool.h"
#include "problems/common/rotation.h"
#include "problems/relative_pose/geometry.h"

namespace certigeo::relative_pose {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
// Parents split per batch (4 children each); the batch does not depend on the thread count.
constexpr int kParentsPerBatch = 256;
// Angular padding of every widened arc, so rounding never drops a touching arc (bound safety),
// plus the error of FastAtan2 in each of the two dihedral angles of an arc's centre.
using internal::kFastAtanError;
constexpr double kPad = 1e-9 + 2.0 * kFastAtanError;
constexpr int kNoCeiling = 1 << 30;

struct Frame {
  Eigen::Vector3d c, g, h;  // right-handed: g x h = c
  explicit Frame(const Eigen::Vector3d& axis) : c(axis.normalized()) {
    g = c.unitOrthogonal();
    h = c.cross(g);
  }
};

// atan on [-1, 1] by the polynomial of Abramowitz & Stegun 4.4.49 (|error| <= 2e-8; checked on
// a fine grid by the tests), a fraction of the cost of std::atan2 in the innermost loop.
inline double AtanUnit(double x) {
  const double x2 = x * x;
  return x * (1.0 + x2 * (-0.3333314528 +
                          x2 * (0.1999355085 +
                                x2 * (-0.1420889944 +
                                      x2 * (0.1065626393 +
                                            x2 * (-0.0752896400 +
                                                  x2 * (0.0429096138 +
                                                        x2 * (-0.0161657367 +
                                                              x2 * 0.0028662257))))))));
}

// atan2 within kFastAtanError (the bounds pad every arc by it).  Branch-free, so the loops over
// all matches vectorize.
inline double FastAtan2Impl(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  double a = AtanUnit(lo / (hi > 0.0 ? hi : 1.0));
  a = ay > ax ? kHalfPi - a : a;
  a = x < 0.0 ? kPi - a : a;
  return y < 0.0 ? -a : a;
}

// An upper bound on asin(x) for 0 <= x < 1: asin x = sum c_n x^(2n+1) with c_n <= 1/6 for
// n >= 1, so asin x <= x + x^3 / (6 (1 - x^2)); exact std::asin above 1/2.
double AsinUpperImpl(double x) {
  if (x >= 0.5) return std::asin(x);
  const double x2 = x * x;
  return x + x * x2 / (6.0 * (1.0 - x2));
}

// Smallest sin of a polar angle within b of the one with (sin, cos) = (s, co); 0 if that range
// reaches a pole.
double MinSin(double s, double co, double sin_b, double cos_b) {
  if (sin_b == 0.0) return s;
  if (std::abs(co) >= cos_b) return 0.0;
  return s * cos_b - std::abs(co) * sin_b;
}

// Largest change of the dihedral angle of a bearing at polar angle (s, co) when it turns by at
// most b about an axis perpendicular to the pole (see the header); >= pi/2 means "any".
double DihedralShift(double s, double co, double sin_b, double cos_b) {
  if (sin_b == 0.0) return 0.0;
  const double x = (1.0 - cos_b) + std::abs(co) / s * sin_b;
  return x >= 1.0 ? kHalfPi : AsinUpperImpl(x);
}

// The same shift for epipoles in a cube-map square, from the square's extent across the plane
// (c, f).  With e = Q c (Q about k, perpendicular to c, by gamma) and f = A k + B (c x k) + C c,
// the turn changes only the second tangent coordinate, by D with |D| <= |B| (1 - cos gamma) +
// |C| sin gamma, so the dihedral angle moves by asin(|A| |D| / (|v| |v'|)) (|v| = s, |v'| >= m,
// valid while DihedralShift's argument is below 1).  Since |A| sin gamma = |e . (c x f)| <= p
// (p: its max over the square) and |A B| <= s^2 / 2, the argument is at most
// (s^2 (1 - cos b) / 2 + |co| p) / (s m).  Sharper than the cap's |cot a| sin b when the square
// is narrow across (c, f).
double SquareShift(double s, double co, double m, double p, double cos_b) {
  const double x = (0.5 * s * s * (1.0 - cos_b) + std::abs(co) * p) / (s * m);
  return x >= 1.0 ? kHalfPi : AsinUpperImpl(x);
}

// Bearings of one view as three coordinate arrays (so the per-match loops vectorize).
struct Bearings {
  std::vector<double> x, y, z;
  explicit Bearings(const std::vector<Eigen::Vector3d>& f) {
    for (const Eigen::Vector3d& v : f) {
      x.push_back(v.x());
      y.push_back(v.y());
      z.push_back(v.z());
    }
  }
  size_t size() const { return x.size(); }
};

// One view's per-match terms for a cap of epipoles (centre frame, radius b).
struct ViewTerms {
  std::vector<double> angle;    // dihedral angle of the bearing around the centre
  std::vector<double> sin_c;    // sin of its polar angle at the centre
  std::vector<double> sin_min;  // smallest sin within the cap (0: the cap reaches the bearing)
  std::vector<double> shift;    // largest dihedral shift within the cap (pi/2: any)
  std::vector<double> cos_c;    // cos of the polar angle at the centre
  std::vector<double> inv_sin_min;  // 1 / sin_min (0 where sin_min is 0)

  // `corners` (optional): q_j = corner_j x centre of a cube-map square inside the cap, which
  // sharpen the dihedral shift (see SquareShift).
  void Compute(const Bearings& f, const Frame& fr, double b,
               const std::array<Eigen::Vector3d, 4>* corners = nullptr) {
    const size_t n = f.size();
    angle.resize(n);
    sin_c.resize(n);
    sin_min.resize(n);
    shift.resize(n);
    cos_c.resize(n);
    inv_sin_min.resize(n);
    const double* fx = f.x.data();
    const double* fy = f.y.data();
    const double* fz = f.z.data();
    for (size_t i = 0; i < n; ++i) {  // vectorized: coordinates in the frame, angle, sin
      const double x = fx[i] * fr.g.x() + fy[i] * fr.g.y() + fz[i] * fr.g.z();
      const double y = fx[i] * fr.h.x() + fy[i] * fr.h.y() + fz[i] * fr.h.z();
      cos_c[i] = fx[i] * fr.c.x() + fy[i] * fr.c.y() + fz[i] * fr.c.z();
      angle[i] = FastAtan2Impl(y, x);
      sin_c[i] = std::sqrt(x * x + y * y);
    }
    const double sb = std::sin(b), cb = std::cos(b);
    for (size_t i = 0; i < n; ++i) {
      sin_min[i] = MinSin(sin_c[i], cos_c[i], sb, cb);
      shift[i] = sin_min[i] > 0.0 ? DihedralShift(sin_c[i], cos_c[i], sb, cb) : kHalfPi;
      inv_sin_min[i] = sin_min[i] > 0.0 ? 1.0 / sin_min[i] : 0.0;
      if (corners != nullptr && shift[i] < kHalfPi) {
        double p = 0.0;  // max over the square of |e . (c x f)| (times cos b)
        for (const Eigen::Vector3d& q : *corners) {
          p = std::max(p, std::abs(fx[i] * q.x() + fy[i] * q.y() + fz[i] * q.z()));
        }
        // + 1e-15: the cancellation in corner x centre for tiny squares (absolute rounding).
        shift[i] = std::min(shift[i],
                            SquareShift(sin_c[i], cos_c[i], sin_min[i], p / cb + 1e-15, cb));
      }
    }
  }
};

// Arcs on the circle of period pi (theta and theta + pi are the twisted pair) and their depth.
class ArcSet {
 public:
  void Clear() {
    lo_.clear();
    len_.clear();
  }
  // The arc centre +- half, half < pi/2.
  void Add(double centre, double half) {
    double lo = centre - half;
    while (lo < 0.0) lo += kPi;
    while (lo >= kPi) lo -= kPi;
    lo_.push_back(lo);
    len_.push_back(2.0 * half);
  }
  int size() const { return static_cast<int>(lo_.size()); }

  // Depth counted per bin of [0, pi): an arc counted in every bin it touches gives an upper
  // bound on the exact depth; counted only in the bins it covers whole, a lower bound (some
  // point is in that many arcs).  O(N + bins): settles most cells without sorting.
  int BinnedUpper() { return Binned(false); }
  int BinnedLower() { return Binned(true); }

  // After BinnedUpper(): the exact depth where it matters.  Only the bins whose touch count
  // exceeds `floor` can hold a point deeper than floor; in each, the depth is the stabbing
  // number of the few arcs clipped to that bin.  Returns the exact depth when it exceeds floor,
  // otherwise floor (also an upper bound then).  Falls back to the full sweep when many bins
  // qualify.
  int DepthAbove(int floor, int ceiling) {
    candidates_.clear();
    for (int k = 0; k < kBins; ++k) {
      if (touch_[k] > floor) candidates_.push_back(k);
    }
    if (candidates_.size() > 12) {
      double theta = 0.0;
      return std::max(floor, ExactDepth(ceiling, &theta));
    }
    int top = floor;
    for (int bin : candidates_) {
      // The bin's range, widened past the rounding of floor(angle * kScale) that assigned
      // angles to bins, so every point counted in this bin is inside it.
      const double b0 = bin / kScale - 1e-12, b1 = (bin + 1) / kScale + 1e-12;
      starts_.clear();
      ends_.clear();
      const auto clip = [&](double lo, double hi) {
        if (lo <= b1 && hi >= b0) {
          starts_.push_back(std::max(lo, b0));
          ends_.push_back(std::min(hi, b1));
        }
      };
      for (size_t k = 0; k < lo_.size(); ++k) {
        const double hi = lo_[k] + len_[k];
        clip(lo_[k], std::min(hi, kPi));
        if (hi > kPi) clip(0.0, hi - kPi);  // the wrapped part
      }
      top = std::max(top, SweepSorted(ceiling));
      if (top >= ceiling) break;
    }
    return top;
  }

  // Exact depth by a sweep over the sorted starts and ends (closed arcs: at equal angles starts
  // come first), stopped once it reaches `ceiling`; *theta: middle of the deepest arc.
  int ExactDepth(int ceiling, double* theta) {
    starts_.clear();
    ends_.clear();
    for (size_t k = 0; k < lo_.size(); ++k) {
      const double hi = lo_[k] + len_[k];
      starts_.push_back(lo_[k]);
      if (hi < kPi) {
        ends_.push_back(hi);
      } else {  // wraps past pi: [lo, pi] and [0, hi - pi]
        ends_.push_back(kPi);
        starts_.push_back(0.0);
        ends_.push_back(hi - kPi);
      }
    }
    return SweepSorted(ceiling, theta);
  }

 private:
  static constexpr int kBins = 128;
  static constexpr double kScale = kBins / std::numbers::pi;

  // Sorts starts_ and ends_ and returns the depth of the closed arcs they delimit (starts first
  // at equal angles), stopped at `ceiling`; *theta: middle of the deepest arc.
  int SweepSorted(int ceiling, double* theta = nullptr) {
    std::sort(starts_.begin(), starts_.end());
    std::sort(ends_.begin(), ends_.end());
    int top = 0;
    if (theta) *theta = 0.0;
    size_t e = 0;
    for (size_t k = 0; k < starts_.size(); ++k) {
      while (e < ends_.size() && ends_[e] < starts_[k]) ++e;
      const int depth = static_cast<int>(k + 1 - e);
      if (depth > top) {
        top = depth;
        if (theta) {  // between this start and the next event: inside every arc counted
          const double next_start = k + 1 < starts_.size() ? starts_[k + 1] : kPi;
          const double next_end = e < ends_.size() ? ends_[e] : kPi;
          *theta = 0.5 * (starts_[k] + std::min(next_start, next_end));
        }
        if (top >= ceiling) break;
      }
    }
    return top;
  }

  // Touch (whole = false) or cover counts per bin; their maximum.  The touch counts are kept
  // for DepthAbove.
  int Binned(bool whole) {
    diff_.assign(kBins + 1, 0);
    for (size_t k = 0; k < lo_.size(); ++k) {
      const double a = lo_[k] * kScale, b = (lo_[k] + len_[k]) * kScale;
      // Bins [first, last); last may pass kBins (the arc wraps).  Truncation toward zero:
      // touched bins are over-, covered bins under-counted, both on the safe side.
      int first = whole ? static_cast<int>(a) + 1 : std::min(kBins - 1, static_cast<int>(a));
      int last = whole ? static_cast<int>(b) : static_cast<int>(b) + 1;
      if (first >= last) continue;
      if (first >= kBins) {  // (cover only, start within an ulp of pi) wholly in the wrap
        first -= kBins;
        last -= kBins;
      }
      ++diff_[first];
      if (last <= kBins) {
        --diff_[last];
      } else {
        --diff_[kBins];
        ++diff_[0];
        --diff_[std::min(kBins, last - kBins)];
      }
    }
    int depth = 0, top = 0;
    if (!whole) touch_.resize(kBins);
    for (int k = 0; k < kBins; ++k) {
      depth += diff_[k];
      top = std::max(top, depth);
      if (!whole) touch_[k] = depth;
    }
    return top;
  }

  std::vector<double> lo_, len_, starts_, ends_;
  std::vector<int> diff_, touch_, candidates_;
};

// R with R c1 = c2 turned by theta about c2 (frames as in the header), and the model (R, c2).
RelativePoseModel ModelFromEpipoles(const Frame& a, const Frame& b, double theta) {
  Eigen::Matrix3d F1, F2;
  F1 << a.g, a.h, a.c;
  F2 << b.g, b.h, b.c;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, b.c).toRotationMatrix() * F2 * F1.transpose();
  return ModelFromPose(R, b.c);
}

using Square = CubeMapSquare;

Eigen::Vector3d FacePoint(int face, double u, double v) {
  Eigen::Vector3d p;
  const int axis = face / 2;
  p[axis] = face % 2 ? -1.0 : 1.0;
  p[(axis + 1) % 3] = u;
  p[(axis + 2) % 3] = v;
  return p.normalized();
}

struct Cap {
  Eigen::Vector3d centre;
  double radius = 0.0;
  std::array<Eigen::Vector3d, 4> q;  // corner_j x centre (unit corners)
};

// The square's spherical image is the geodesic hull of its corners (gnomonic projection maps
// great circles to lines), so the cap around the centre direction through the farthest corner
// holds it.
Cap SquareCap(const Square& s) {
  Cap cap;
  cap.centre = FacePoint(s.face, s.u, s.v);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = FacePoint(s.face, s.u + ((k & 1) ? s.half : -s.half),
                                        s.v + ((k & 2) ? s.half : -s.half));
    cap.q[k] = p.cross(cap.centre);
    cap.radius = std::max(cap.radius, std::atan2(cap.q[k].norm(), cap.centre.dot(p)));
  }
  cap.radius *= 1.0 + 1e-12;
  return cap;
}

struct Cell {
  Square s1, s2;
  int bound = 0;
  bool exact = true;   // false: bound is a looser one (the cell was known to beat `threshold`)
  int threshold = -1;  // the incumbent when it was bounded
  double r1 = 0.0, r2 = 0.0;  // SquareCap radii of s1, s2
  double radius() const { return std::max(r1, r2); }
};

// Open cells by bound: one stack per bound value (bounds are small integers), so push and pop
// are O(1) however many cells are open; the top bucket is worked depth first, which reaches good
// witnesses early.
class OpenCells {
 public:
  explicit OpenCells(int max_bound) : buckets_(max_bound + 1) {}
  bool empty() const { return size_ == 0; }
  void push(const Cell& c) {
    buckets_[c.bound].push_back(c);
    top_ = std::max(top_, c.bound);
    ++size_;
  }
  const Cell& top() {  // not empty
    Settle();
    return buckets_[top_].back();
  }
  void pop() {
    Settle();
    buckets_[top_].pop_back();
    --size_;
  }

 private:
  void Settle() {
    while (top_ > 0 && buckets_[top_].empty()) --top_;
  }
  std::vector<std::vector<Cell>> buckets_;
  int top_ = 0;
  size_t size_ = 0;
};

struct EvaluatedCell {
  int bound = -1;
  bool exact = true;  // false: only "above the threshold" is known; bound is a looser one
  int count = -1;  // consensus of the witness at the centres (when the bound beats the threshold)
  double theta = 0.0;  // the witness: ModelFromEpipoles(centres, theta); kept small (no model)

  double r1 = 0.0, r2 = 0.0;  // the cell's SquareCap radii
};

// Per-thread workspace: bounds cells without heap allocation once warmed up.
class alignas(128) CellEvaluator {
 public:
  CellEvaluator(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                double epsilon)
      : f1_(f1), f2_(f2), b1_(f1), b2_(f2), epsilon_(epsilon) {}

  // The four children of `parent` (its square `split` = 0 or 1 halved), in child order; the
  // other view's terms are shared by all four.
  void EvaluateChildren(const Cell& parent, int split, int threshold, Cell children[4],
                        EvaluatedCell out[4]) {
    const Square& fixed_square = split == 0 ? parent.s2 : parent.s1;
    const Cap fixed_cap = SquareCap(fixed_square);
    const Frame fixed_frame(fixed_cap.centre);
    ViewTerms& fixed_terms = split == 0 ? v2_ : v1_;
    ViewTerms& moving_terms = split == 0 ? v1_ : v2_;
    fixed_terms.Compute(split == 0 ? b2_ : b1_, fixed_frame, fixed_cap.radius, &fixed_cap.q);
    const Square& s = split == 0 ? parent.s1 : parent.s2;
    const double h = 0.5 * s.half;
    for (int k = 0; k < 4; ++k) {
      children[k] = parent;
      Square& t = split == 0 ? children[k].s1 : children[k].s2;
      t.half = h;
      t.u = s.u + ((k & 1) ? h : -h);
      t.v = s.v + ((k & 2) ? h : -h);
      const Cap cap = SquareCap(t);
      const Frame frame(cap.centre);
      moving_terms.Compute(split == 0 ? b1_ : b2_, frame, cap.radius, &cap.q);
      out[k] = split == 0 ? Evaluate(frame, fixed_frame, parent.bound, threshold)
                          : Evaluate(fixed_frame, frame, parent.bound, threshold);
      out[k].r1 = split == 0 ? cap.radius : fixed_cap.radius;
      out[k].r2 = split == 0 ? fixed_cap.radius : cap.radius;
    }
  }

  // Terms of the caps (a, r1) and (b, r2), for Evaluate / Witness.
  void SetCaps(const Frame& a, double r1, const Frame& b, double r2) {
    v1_.Compute(b1_, a, r1);
    v2_.Compute(b2_, b, r2);
  }

  // The exact bound of one cell (for a cell whose inherited bound went stale).
  EvaluatedCell EvaluateExactly(const Cell& cell, int threshold) {
    const Cap c1 = SquareCap(cell.s1), c2 = SquareCap(cell.s2);
    const Frame a(c1.centre), b(c2.centre);
    v1_.Compute(b1_, a, c1.radius, &c1.q);
    v2_.Compute(b2_, b, c2.radius, &c2.q);
    EvaluatedCell out = Evaluate(a, b, cell.bound, threshold, false);
    out.r1 = c1.radius;
    out.r2 = c2.radius;
    return out;
  }

  // Bound of the caps whose terms are in v1_, v2_ (frames a, b: their centres); with a witness
  // at the centres when the bound exceeds the threshold.
  EvaluatedCell Evaluate(const Frame& a, const Frame& b, int ceiling, int threshold,
                     bool allow_inexact = true) {
    EvaluatedCell out;
    const int n = static_cast<int>(f1_.size());
    int always = 0;
    arcs_.Clear();
    for (int i = 0; i < n; ++i) {
      // Relative slack on the shifts and on r: rounding there grows as epsilon shrinks (sin a
      // may be as small as epsilon) and asin is steep near 1; kPad alone is absolute.
      const double widen = (v1_.shift[i] + v2_.shift[i]) * (1.0 + 1e-12) + kPad;
      // r = epsilon / (min sin a1 * min sin a2); rounding of the product is covered by kPad.
      const double r = epsilon_ * v1_.inv_sin_min[i] * v2_.inv_sin_min[i] * (1.0 + 1e-12);
      if (v1_.sin_min[i] <= 0.0 || v2_.sin_min[i] <= 0.0 || r >= 1.0 || widen >= kHalfPi) {
        ++always;  // a bearing may coincide with its epipole, or the cell is too wide here
        continue;
      }
      const double half = widen + AsinUpperImpl(r);
      if (half >= kHalfPi) {
        ++always;
        continue;
      }
      arcs_.Add(v2_.angle[i] - v1_.angle[i], half);
    }
    // Cheap bounds first (each valid); the sweep only when they leave the question "does the
    // cell beat the threshold?" open.  A cell known to beat it keeps its binned upper bound
    // (capped at the parent's), marked inexact.
    out.bound = std::min(ceiling, always + arcs_.size());
    if (out.bound > threshold) {
      out.bound = std::min(out.bound, always + arcs_.BinnedUpper());
      if (allow_inexact && threshold >= 0 && out.bound > threshold &&
          always + arcs_.BinnedLower() > threshold) {
        out.exact = false;
      } else if (out.bound > threshold) {
        // threshold < 0 (no incumbent): DepthAbove with floor -1 is the exact depth.
        out.bound = std::min(out.bound, always + arcs_.DepthAbove(std::max(-1, threshold - always),
                                                                  ceiling - always));
      }
    }
    if (out.bound > threshold) Witness(a, b, threshold, &out);
    return out;
  }

  // The exact arcs at the centres (slightly narrowed, so the theta found is strictly inside
  // them): a true essential matrix, counted with the InlierSet formula.  Skipped when even
  // their binned depth (arcs widened to AsinUpper, cheap) cannot beat the threshold.
  void Witness(const Frame& a, const Frame& b, int threshold, EvaluatedCell* out) {
    const double eps = epsilon_ * (1.0 - 1e-9);
    const int n = static_cast<int>(f1_.size());
    int always = 0;
    const auto build = [&](bool exact) {
      always = 0;
      arcs_.Clear();
      for (int i = 0; i < n; ++i) {
        const double m = v1_.sin_c[i] * v2_.sin_c[i];
        if (eps >= m) {
          ++always;
          continue;
        }
        const double half = exact ? std::asin(eps / m) : AsinUpperImpl(eps / m) + kPad;
        if (half >= kHalfPi) {
          ++always;
          continue;
        }
        arcs_.Add(v2_.angle[i] - v1_.angle[i], half);
      }
    };
    if (threshold >= 0) {
      build(false);
      if (always + arcs_.BinnedUpper() <= threshold) return;
    }
    build(true);
    double theta = 0.0;
    arcs_.ExactDepth(kNoCeiling, &theta);
    out->theta = theta;
    out->count = CountInliers(f1_, f2_, ModelFromEpipoles(a, b, theta).E, epsilon_);
  }

 private:
  ViewTerms v1_, v2_;
  const std::vector<Eigen::Vector3d>& f1_;
  const std::vector<Eigen::Vector3d>& f2_;
  Bearings b1_, b2_;
  double epsilon_;
  ArcSet arcs_;
};

}  // namespace

int EpipoleCapBound(const RelativePoseData& data, const Eigen::Vector3d& c1, double b1,
                    const Eigen::Vector3d& c2, double b2) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  CellEvaluator ev(f1, f2, data.epsilon);
  const Frame a(c1), b(c2);
  ev.SetCaps(a, std::abs(b1), b, std::abs(b2));  // a negative radius would shrink the arcs
  return ev.Evaluate(a, b, kNoCeiling, -1).bound;
}

Eigen::Vector3d CubeMapPoint(int face, double u, double v) { return FacePoint(face, u, v); }

int EpipoleCellBound(const RelativePoseData& data, const CubeMapSquare& s1,
                     const CubeMapSquare& s2) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  CellEvaluator ev(f1, f2, data.epsilon);
  Cell cell;
  cell.s1 = s1;
  cell.s2 = s2;
  cell.bound = data.size();
  return ev.EvaluateExactly(cell, -1).bound;
}

RelativePoseModel BestRotationForEpipoles(const RelativePoseData& data, const Eigen::Vector3d& e1,
                                          const Eigen::Vector3d& e2, int* count) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  CellEvaluator ev(f1, f2, data.epsilon);
  const Frame a(e1), b(e2);
  ev.SetCaps(a, 0.0, b, 0.0);
  EvaluatedCell out;
  ev.Witness(a, b, -1, &out);
  *count = out.count;
  return ModelFromEpipoles(a, b, out.theta);
}

namespace internal {
double FastAtan2(double y, double x) { return FastAtan2Impl(y, x); }
double AsinUpper(double x) { return AsinUpperImpl(x); }
}  // namespace internal

EpipoleSearchResult SearchEpipoles(const RelativePoseData& data,
                                   const RelativePoseModel& incumbent,
                                   const EpipoleSearchOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  EpipoleSearchResult res;
  // Only a true essential matrix may be the incumbent: R projected onto SO(3), E = [t]x R.
  res.best = ModelFromPose(problems::ProjectToRotation(incumbent.R), incumbent.t);
  res.best_count = CountInliers(f1, f2, res.best.E, data.epsilon);

  OpenCells open(data.size());
  for (int face1 : {0, 2, 4}) {  // e1 on +x, +y, +z: one of each antipodal pair
    for (int face2 = 0; face2 < 6; ++face2) {
      Cell c;
      c.s1.face = face1;
      c.s2.face = face2;
      c.bound = data.size();
      c.r1 = SquareCap(c.s1).radius;
      c.r2 = SquareCap(c.s2).radius;
      open.push(c);
    }
  }
  const int threads = std::max(1, options.num_threads);
  bnb::ThreadPool pool(threads);
  std::vector<CellEvaluator> evaluators;
  std::vector<int> free_ids;
  for (int k = 0; k < threads; ++k) {
    evaluators.emplace_back(f1, f2, data.epsilon);
    free_ids.push_back(k);
  }
  std::mutex free_mutex;
  std::vector<Cell> too_small;  // cells below min_radius: left open, re-bounded at the end
  // A task splits a parent (split 0 / 1: which square) into four children, or re-bounds one
  // cell exactly (kRebound); results go to the task's four slots.
  constexpr int kRebound = 2;
  std::vector<Cell> tasks, children;
  std::vector<int> splits;
  std::vector<EvaluatedCell> results;
  std::vector<std::uint8_t> skipped;
  while (!open.empty() && open.top().bound > res.best_count) {
    if ((options.max_nodes > 0 && res.nodes >= options.max_nodes) ||
        (options.time_limit_s > 0 && elapsed() > options.time_limit_s)) {
      res.hit_limit = true;
      break;
    }
    tasks.clear();
    splits.clear();
    while (static_cast<int>(tasks.size()) < kParentsPerBatch && !open.empty() &&
           open.top().bound > res.best_count) {
      const Cell c = open.top();
      open.pop();
      if (!c.exact && c.threshold < res.best_count) {
        // Known only to beat an older incumbent: bound it exactly against the current one.
        tasks.push_back(c);
        splits.push_back(kRebound);
      } else if (c.radius() < options.min_radius) {
        too_small.push_back(c);
      } else {  // split the square with the larger cap
        tasks.push_back(c);
        splits.push_back(c.r1 >= c.r2 ? 0 : 1);
      }
    }
    if (tasks.empty()) break;
    const size_t slots = 4 * tasks.size();
    children.assign(slots, Cell{});
    results.assign(slots, EvaluatedCell{});
    skipped.assign(tasks.size(), 0);
    const int threshold = res.best_count;  // fixed per batch: deterministic for any threads
    // One task per index, on whichever thread is free (task costs vary a lot); each running
    // task checks out an evaluator of its own.
    auto work = [&](int index) {
      const size_t k = static_cast<size_t>(index);
      if (options.time_limit_s > 0 && elapsed() > options.time_limit_s) {
        skipped[k] = 1;  // the cell goes back unchanged (its bound stays valid)
        return;
      }
      int id;
      {
        std::lock_guard<std::mutex> lock(free_mutex);
        id = free_ids.back();
        free_ids.pop_back();
      }
      if (splits[k] == kRebound) {
        children[4 * k] = tasks[k];
        results[4 * k] = evaluators[id].EvaluateExactly(tasks[k], threshold);
      } else {
        evaluators[id].EvaluateChildren(tasks[k], splits[k], threshold, &children[4 * k],
                                        &results[4 * k]);
      }
      std::lock_guard<std::mutex> lock(free_mutex);
      free_ids.push_back(id);
    };
    pool.ParallelFor(static_cast<int>(tasks.size()), work);
    for (size_t k = 0; k < slots; ++k) {  // incumbent updates in batch order
      if (!skipped[k / 4] && results[k].count > res.best_count) {
        const Cell& c = children[k];
        const RelativePoseModel m =
            ModelFromEpipoles(Frame(FacePoint(c.s1.face, c.s1.u, c.s1.v)),
                              Frame(FacePoint(c.s2.face, c.s2.u, c.s2.v)), results[k].theta);
        const int count = CountInliers(f1, f2, m.E, data.epsilon);  // the same computation
        if (count > res.best_count) {
          res.best_count = count;
          res.best = m;
        }
      }
    }
    for (size_t t = 0; t < tasks.size(); ++t) {
      if (skipped[t]) {
        res.hit_limit = true;
        open.push(tasks[t]);
        continue;
      }
      const size_t used = splits[t] == kRebound ? 1 : 4;
      res.nodes += static_cast<std::int64_t>(used);
      for (size_t k = 4 * t; k < 4 * t + used; ++k) {
        Cell c = children[k];
        c.bound = results[k].bound;  // <= the parent's (Evaluate caps it there)
        c.exact = results[k].exact;
        c.threshold = threshold;
        c.r1 = results[k].r1;
        c.r2 = results[k].r2;
        if (c.bound > res.best_count) open.push(c);
      }
    }
  }
  // Cells too small to split, re-bounded against the final incumbent (theirs may be stale).
  int open_max = -1;
  for (const Cell& c : too_small) {
    const EvaluatedCell e = evaluators[0].EvaluateExactly(c, res.best_count);
    open_max = std::max(open_max, e.bound);
  }
  CloseSearch(open_max, open.empty() ? -1 : open.top().bound, &res);
  return res;
}

}  // namespace certigeo::relative_pose
