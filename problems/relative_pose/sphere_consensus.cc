#include "problems/relative_pose/sphere_consensus.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace certigeo::relative_pose {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Event {
  double angle;
  int delta;  // +1 start, -1 end
};

// Adds the closed arc [a, b] (b >= a, b - a < 2 pi) to the events, splitting it at 2 pi.
void AddArc(double a, double b, std::vector<Event>* ev) {
  const double len = b - a;
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  const double end = a + len;
  if (end < kTwoPi) {
    ev->push_back({a, +1});
    ev->push_back({end, -1});
  } else {
    ev->push_back({a, +1});
    ev->push_back({kTwoPi, -1});
    ev->push_back({0.0, +1});
    ev->push_back({end - kTwoPi, -1});
  }
}

}  // namespace

SphereConsensus MaxBandConsensus(const std::vector<Eigen::Vector3d>& n,
                                 const std::vector<double>& c, double slack, int stop_above) {
  const int m = static_cast<int>(n.size());
  // Normalized bands |t . u_i| <= a_i; a_i >= 1 covers the whole sphere.
  std::vector<Eigen::Vector3d> u(m);
  std::vector<double> a(m);
  std::vector<int> partial;
  int full = 0;
  for (int i = 0; i < m; ++i) {
    const double len = n[i].norm();
    const double ai = len > 0.0 ? c[i] / len + slack : INFINITY;
    if (ai >= 1.0) {
      ++full;
      continue;
    }
    u[i] = n[i] / len;
    a[i] = ai;
    partial.push_back(i);
  }
  SphereConsensus best;
  best.count = full;
  if (!partial.empty()) best.t = u[partial[0]].unitOrthogonal();
  int best_circle = -1;
  double best_side = 1.0, best_angle = 0.0;
  std::vector<Event> ev;
  for (int i : partial) {
    for (double side : {1.0, -1.0}) {
      // Boundary circle t(th) = side a_i u_i + rho (cos th e1 + sin th e2).
      const Eigen::Vector3d e1 = u[i].unitOrthogonal(), e2 = u[i].cross(e1);
      const double rho = std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      const Eigen::Vector3d centre = side * a[i] * u[i];
      ev.clear();
      int always = 1;  // the circle lies in band i
      for (int j : partial) {
        if (j == i) continue;
        // t(th) . u_j = p + A cos(th - phi).
        const double p = centre.dot(u[j]);
        const double x = rho * e1.dot(u[j]), y = rho * e2.dot(u[j]);
        const double A = std::hypot(x, y);
        if (A < 1e-12) {
          if (std::abs(p) <= a[j] + 1e-12) ++always;
          continue;
        }
        const double lo = (-a[j] - p) / A, hi = (a[j] - p) / A;
        if (lo > 1.0 || hi < -1.0) continue;
        const double phi = std::atan2(y, x);
        const double amin = hi >= 1.0 ? 0.0 : std::acos(hi);
        const double amax = lo <= -1.0 ? std::numbers::pi : std::acos(lo);
        // Small angular margin so rounding never drops a touching arc (upper-bound safety).
        const double pad = slack > 0.0 ? 1e-9 : 0.0;
        if (hi >= 1.0 && lo <= -1.0) {
          ++always;
        } else if (hi >= 1.0) {
          AddArc(phi - amax - pad, phi + amax + pad, &ev);
        } else if (lo <= -1.0) {
          AddArc(phi + amin - pad, phi + kTwoPi - amin + pad, &ev);
        } else {
          AddArc(phi + amin - pad, phi + amax + pad, &ev);
          AddArc(phi - amax - pad, phi - amin + pad, &ev);
        }
      }
      const int floor = std::max(best.count, stop_above);
      if (always + static_cast<int>(ev.size()) / 2 + full <= floor) continue;
      std::sort(ev.begin(), ev.end(), [](const Event& l, const Event& r) {
        return l.angle < r.angle || (l.angle == r.angle && l.delta > r.delta);
      });
      int depth = 0, top = 0;
      double top_angle = 0.0;
      for (size_t k = 0; k < ev.size(); ++k) {
        depth += ev[k].delta;
        if (depth > top) {
          top = depth;
          // Middle of the deepest arc, away from band boundaries (a robust witness).
          top_angle = k + 1 < ev.size() ? 0.5 * (ev[k].angle + ev[k + 1].angle) : ev[k].angle;
        }
      }
      if (full + always + top > best.count) {
        best.count = full + always + top;
        best.t = centre + rho * (std::cos(top_angle) * e1 + std::sin(top_angle) * e2);
        best_circle = i;
        best_side = side;
        best_angle = top_angle;
        if (stop_above >= 0 && best.count > stop_above) {
          best.exact = false;
          break;
        }
      }
    }
    if (!best.exact) break;
  }
  if (slack == 0.0 && best_circle >= 0) {
    // Witness mode: the point found lies on band best_circle's boundary, where rounding can
    // drop that band.  Pull it inward a little and report the depth actually attained.
    auto depth = [&](const Eigen::Vector3d& t) {
      int d = full;
      for (int j : partial) d += std::abs(t.dot(u[j])) <= a[j] ? 1 : 0;
      return d;
    };
    const Eigen::Vector3d e1 = u[best_circle].unitOrthogonal(), e2 = u[best_circle].cross(e1);
    const Eigen::Vector3d dir = std::cos(best_angle) * e1 + std::sin(best_angle) * e2;
    int got = -1;
    Eigen::Vector3d chosen = best.t;
    for (double shrink : {1e-9, 1e-6, 1e-4, 1e-2}) {
      const double ai = a[best_circle] * (1.0 - shrink);
      const Eigen::Vector3d t =
          (best_side * ai * u[best_circle] + std::sqrt(std::max(0.0, 1.0 - ai * ai)) * dir)
              .normalized();
      const int d = depth(t);
      if (d > got) {
        got = d;
        chosen = t;
      }
    }
    best.t = chosen;
    best.count = got;
  }
  best.t.normalize();
  return best;
}

}  // namespace certigeo::relative_pose
