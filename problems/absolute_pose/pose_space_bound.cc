#include "problems/absolute_pose/pose_space_bound.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include <Eigen/Geometry>

namespace certigeo::absolute_pose {

namespace {

// Arc endpoints are kept as "diamond angles": a monotone stand-in for atan2(y, x) on [0, 4)
// that costs one division.  The stab only needs the endpoints' order, so the per-pair atan2,
// acos and cos of the bound are replaced by products (arcs are rotated as unit vectors).
constexpr double kFullTurn = 4.0;

inline double DiamondAngle(double x, double y) {
  if (y >= 0) return x >= 0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// The inverse, as an angle in radians (only for the stab point).
double AngleFromDiamond(double p) {
  double x, y;
  if (p < 1.0) {
    x = 1.0 - p, y = p;
  } else if (p < 2.0) {
    x = 1.0 - p, y = 2.0 - p;
  } else if (p < 3.0) {
    x = p - 3.0, y = 2.0 - p;
  } else {
    x = p - 3.0, y = p - 4.0;
  }
  return std::atan2(y, x);
}

struct Event {
  double angle;  // diamond angle
  int delta;     // weight entering (+) or leaving (-)
  bool operator<(const Event& o) const {
    return angle < o.angle || (angle == o.angle && delta > o.delta);  // enter before leave
  }
};

// Maximum total weight of arcs with a common point, and that point (diamond angle).  Full
// circles are counted in `always`.
int MaxStab(std::vector<Event>& ev, int always, double* where) {
  // Arcs were split so that every event lies in [0, 4).
  std::sort(ev.begin(), ev.end());
  int cur = 0, best = 0;
  *where = 0.0;
  for (const Event& e : ev) {
    cur += e.delta;
    if (cur > best) {
      best = cur;
      *where = e.angle;
    }
  }
  return always + best;
}

// The arc of half-width h (cos_h, sin_h; h in (0, pi)) around the unit direction (mx, my).
void AddArc(double mx, double my, double cos_h, double sin_h, int weight, std::vector<Event>* ev) {
  const double lo = DiamondAngle(mx * cos_h + my * sin_h, my * cos_h - mx * sin_h);
  const double hi = DiamondAngle(mx * cos_h - my * sin_h, my * cos_h + mx * sin_h);
  if (lo <= hi) {
    ev->push_back({lo, weight});
    ev->push_back({hi, -weight});
  } else {  // through angle 0
    ev->push_back({lo, weight});
    ev->push_back({kFullTurn, -weight});
    ev->push_back({0.0, weight});
    ev->push_back({hi, -weight});
  }
}

// Half-width from its cosine `rhs`, widened for round-off (lowering the cosine by 1e-9 widens
// the arc by at least 1e-9 rad).  Returns false for an empty arc; *full for the whole circle.
bool ArcFromCosine(double rhs, double* cos_h, double* sin_h, bool* full) {
  *full = false;
  if (rhs > 1.0) return false;
  *cos_h = rhs - 1e-9;
  if (*cos_h <= -1.0) {
    *full = true;
    return true;
  }
  *sin_h = std::sqrt(std::max(0.0, 1.0 - *cos_h * *cos_h));
  return true;
}

}  // namespace

int AnchorBound(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& cand,
                int num_required, const Eigen::Vector3d& centre, double half,
                Eigen::Matrix3d* R_best, std::vector<std::uint8_t>* impossible_out,
                int prune_at) {
  const int m = static_cast<int>(cand.size());
  if (impossible_out) impossible_out->assign(m, 0);
  const bool prior = data.prior_R && data.max_rotation_deg < 180.0;
  const double prior_rad = data.max_rotation_deg * M_PI / 180.0;
  const double rc = std::sqrt(3.0) * half * (1.0 + 1e-9);
  std::vector<Eigen::Vector3d> u(m);
  std::vector<double> e(m), cos_e(m), sin_e(m);
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d y = data.points[cand[k]] - centre;
    const double d = y.norm();
    u[k] = d > 0 ? Eigen::Vector3d(y / d) : Eigen::Vector3d::UnitZ();
    if (d > rc) {
      // e = tol + asin(x) + 1e-9, x = rc/d; its cosine and sine by the angle-sum formulas (and
      // the 1e-9 to first order, far below that margin itself), without a cos/sin per box.
      const double x = rc / d, cx = std::sqrt(std::max(0.0, 1.0 - x * x));
      const double tc = geo.tol_cos[cand[k]], ts = geo.tol_sin[cand[k]];
      e[k] = geo.tol_angle[cand[k]] + std::asin(x) + 1e-9;
      const double c0 = tc * cx - ts * x, s0 = ts * cx + tc * x;
      cos_e[k] = c0 - 1e-9 * s0;
      sin_e[k] = s0 + 1e-9 * c0;
    } else {
      e[k] = M_PI;
      cos_e[k] = -1.0;
      sin_e[k] = 0.0;
    }
  }
  // Anchors: the required matches whose direction is well known over the box (min of their
  // bounds: each is an inlier of every solution), else every candidate (max of the bounds: a
  // solution is bounded through any of its inliers).  The weak case is a box next to a
  // required match's own 3D point.
  constexpr double kWeakAnchor = 0.3;
  bool min_mode = false;
  for (int a = 0; a < num_required; ++a) min_mode = min_mode || e[a] < kWeakAnchor;
  const int big = m + 2;  // weight of a required arc (and the prior's): all stabbed together
  int result = min_mode ? m : -1;
  bool any_anchor = false;
  std::vector<Event> ev;
  const int anchors = min_mode ? num_required : m;
  for (int a = 0; a < anchors; ++a) {
    if (e[a] >= 0.5 * M_PI) continue;  // the anchor's direction is unknown over this box
    any_anchor = true;
    const Eigen::Vector3d& fa = geo.bearing[cand[a]];
    const Eigen::Matrix3d Ra = Eigen::Quaterniond::FromTwoVectors(u[a], fa).toRotationMatrix();
    const Eigen::Vector3d& b1 = geo.basis1[cand[a]];
    const Eigen::Vector3d& b2 = geo.basis2[cand[a]];
    const int row = cand[a] * data.size();
    ev.clear();
    int always = 0, required_needed = 0;
    bool impossible = false;
    if (prior) {
      // angle(Rot(f_a, phi) R_a, R0) <= theta + e_a (Q moves R by at most e_a):
      // trace(Rot(f_a, phi) M), M = R_a R0', is c0 + A cos(phi) + B sin(phi).
      const double lim = prior_rad + e[a];
      if (lim < M_PI) {
        const Eigen::Matrix3d M = Ra * data.prior_R->transpose();
        Eigen::Matrix3d fx;
        fx << 0, -fa.z(), fa.y(), fa.z(), 0, -fa.x(), -fa.y(), fa.x(), 0;
        const double c0 = fa.dot(M * fa);
        const double A = M.trace() - c0, B = (fx * M).trace();
        const double need = 1.0 + 2.0 * std::cos(lim) - 1e-9 - c0;
        const double rho = std::hypot(A, B);
        required_needed += big;
        double cos_h = 0.0, sin_h = 0.0;
        bool full = false;
        if (need <= -rho) {
          always += big;
        } else if (need > rho || !ArcFromCosine(need / rho, &cos_h, &sin_h, &full)) {
          impossible = true;
        } else if (full) {
          always += big;
        } else {
          AddArc(A / rho, B / rho, cos_h, sin_h, big, &ev);
        }
      }
    }
    for (int k = 0; k < m && !impossible; ++k) {
      if (k == a) continue;
      const int weight = k < num_required ? big : 1;
      if (k < num_required) required_needed += big;
      const double eps = e[k] + e[a];
      if (eps >= M_PI) {
        always += weight;
        continue;
      }
      const Eigen::Vector3d v = Ra * u[k];
      const double ca = std::clamp(fa.dot(v), -1.0, 1.0);
      const double cb = geo.pair_cos[row + cand[k]];
      const double sa = std::sqrt(std::max(0.0, 1.0 - ca * ca));
      const double sb = geo.pair_sin[row + cand[k]];
      // cos(e_k + e_a) without a cos per pair.
      const double ce = cos_e[k] * cos_e[a] - sin_e[k] * sin_e[a];
      // cos(angle) = ca cb + sa sb cos(dphi): the angle is <= eps iff cos(dphi) >= rhs.
      double cos_h = 0.0, sin_h = 0.0;
      bool full = false, nonempty;
      if (sa * sb < 1e-12) {
        nonempty = ca * cb + sa * sb >= ce - 1e-12;
        full = nonempty;
      } else {
        nonempty = ArcFromCosine((ce - ca * cb) / (sa * sb), &cos_h, &sin_h, &full);
      }
      if (!nonempty) {
        if (k < num_required) impossible = true;
        // a is an inlier of every solution in min mode: k is not, anywhere in the box.
        if (min_mode && a < num_required && impossible_out) (*impossible_out)[k] = 1;
        continue;
      }
      if (full) {
        always += weight;
        continue;
      }
      // Arc centre phi_f - phi_v as a unit vector: (cos, sin) of phi_v from v's components.
      const double vx = b1.dot(v), vy = b2.dot(v);
      const double vn = std::sqrt(vx * vx + vy * vy);
      const double cv = vx / vn, sv = vy / vn;
      const double cf = geo.pair_azimuth_cos[row + cand[k]];
      const double sf = geo.pair_azimuth_sin[row + cand[k]];
      AddArc(cf * cv + sf * sv, sf * cv - cf * sv, cos_h, sin_h, weight, &ev);
    }
    int bound = -1;
    double where = 0.0;
    // Every arc stabbed at once is an upper bound on the stab: skip the sweep when even that
    // cannot beat prune_at (min mode: the min over anchors then is <= prune_at too).
    int arcs_weight = always;
    for (const Event& x : ev) arcs_weight += x.delta > 0 ? x.delta : 0;
    const int optimistic = arcs_weight < required_needed
                               ? -1
                               : 1 + (num_required - (a < num_required ? 1 : 0)) +
                                     (arcs_weight - required_needed);
    if (!impossible && optimistic <= prune_at && min_mode) {
      return std::max(optimistic, -1);
    }
    if (!impossible && optimistic <= prune_at) {
      bound = optimistic;  // max mode: a valid (loose) bound for this anchor, cheap
    } else if (!impossible) {
      const int stab = MaxStab(ev, always, &where);
      // stab >= required_needed iff every other required arc is stabbed (optional weights
      // sum to less than one required weight); then the anchor, the required and the optional.
      if (stab >= required_needed) {
        bound = 1 + (num_required - (a < num_required ? 1 : 0)) + (stab - required_needed);
      }
    }
    if (R_best && bound >= 0 && (min_mode || bound > result)) {
      *R_best = Eigen::AngleAxisd(AngleFromDiamond(where), fa).toRotationMatrix() * Ra;
    }
    if (min_mode) {
      result = std::min(result, bound);
      if (result < 0) return -1;
    } else {
      result = std::max(result, bound);
    }
  }
  if (!any_anchor) return m;
  if (!min_mode) {
    // A solution whose inliers all went unused as anchors (directions unknown over the box)
    // is bounded by their number only.
    int skipped = 0;
    for (int a = 0; a < m; ++a) skipped += e[a] >= 0.5 * M_PI ? 1 : 0;
    result = std::max(result, skipped);
  }
  return result;
}

namespace {

constexpr double kScoreBelow = 1.0 / 32.0;

struct Box {
  Eigen::Vector3d c;
  double h = 0.0;
  int bound = 0;
  std::vector<int> cand;  // matches still possible (required first), see AnchorBound
  bool operator<(const Box& o) const { return bound < o.bound || (bound == o.bound && h < o.h); }
};

}  // namespace

PoseSpaceResult PoseSpaceBound(const AbsolutePoseData& data, const PoseGeometry& geo,
                               const std::vector<bnb::Fix>& state, int target,
                               std::int64_t max_boxes,
                               std::chrono::steady_clock::time_point deadline) {
  const int n = data.size();
  PoseSpaceResult res;
  std::vector<int> cand;
  int nreq = 0;
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::Zero) {
      cand.push_back(i);
      ++nreq;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::Free) cand.push_back(i);
  }
  int best = target;  // consensus values <= best are not needed
  std::priority_queue<Box> queue;
  queue.push({geo.domain.center, geo.domain.radius, static_cast<int>(cand.size()), cand});
  std::vector<std::uint8_t> impossible;
  bool exhausted = false;
  while (!queue.empty()) {
    if (queue.top().bound <= best) break;
    // The clock is read before every box: one AnchorBound costs O(m^2 log m) (~30 ms at
    // m = 637), so checking only every few hundred boxes overran time limits by many seconds.
    if (res.boxes >= max_boxes || std::chrono::steady_clock::now() > deadline) {
      exhausted = true;
      break;
    }
    Box box = queue.top();
    queue.pop();
    const int box_m = static_cast<int>(box.cand.size());
    for (int k = 0; k < 8; ++k) {
      if (k > 0 && box_m > 64 && std::chrono::steady_clock::now() > deadline) {
        // Out of time within a box: put it back unsplit, so its bound still counts.
        queue.push(std::move(box));
        exhausted = true;
        break;
      }
      Box child;
      child.h = box.h / 2.0;
      child.c = box.c + child.h * Eigen::Vector3d((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0,
                                                   (k & 4) ? 1.0 : -1.0);
      ++res.boxes;
      if ((child.c - geo.domain.center).norm() - std::sqrt(3.0) * child.h > geo.domain.radius) {
        continue;  // outside the domain
      }
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      child.bound =
          AnchorBound(data, geo, box.cand, nreq, child.c, child.h, &R, &impossible, best);
      if (child.bound <= best) continue;
      child.cand.reserve(box_m);
      for (int a = 0; a < box_m; ++a) {
        if (!impossible[a]) child.cand.push_back(box.cand[a]);
      }
      // The pose at the centre with the best arc's rotation: a true pose, scored exactly (on
      // small boxes only: large ones rarely hold a good pose and scoring costs O(N)).
      PoseModel m;
      m.R = R;
      m.t = -R * child.c;
      if (child.h <= kScoreBelow * geo.domain.radius && InDomain(geo.domain, m) &&
          SatisfiesPrior(data, m.R)) {
        const std::vector<int> in = InlierSet(data, m);
        int allowed = 0, required_in = 0;
        for (int i : in) {
          allowed += state[i] != bnb::Fix::One ? 1 : 0;
          required_in += state[i] == bnb::Fix::Zero ? 1 : 0;
        }
        if (required_in == nreq) {
          if (static_cast<int>(in.size()) > res.best_consensus) {
            res.best_consensus = static_cast<int>(in.size());
            res.best = m;
          }
          best = std::max(best, allowed);
        }
      }
      if (child.bound > best) queue.push(child);
    }
    if (exhausted) break;
  }
  res.complete = !exhausted;
  res.upper_bound = exhausted && !queue.empty() ? std::max(best, queue.top().bound) : best;
  return res;
}

}  // namespace certigeo::absolute_pose
