#include "problems/absolute_pose/conflict_graph.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace certigeo::absolute_pose {

void SubtendedAngleRange(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                         const CameraCenterBall& ball, double* lo, double* hi) {
  *lo = 0.0;
  *hi = M_PI;
  const double c = (xi - xj).norm();
  const double di = (xi - ball.center).norm(), dj = (xj - ball.center).norm();
  const double a_lo = di - ball.radius, a_hi = di + ball.radius;
  const double b_lo = dj - ball.radius, b_hi = dj + ball.radius;
  if (!(a_lo > 1e-12) || !(b_lo > 1e-12) || !(c > 0.0)) return;
  auto f = [c](double a, double b) { return (a * a + b * b - c * c) / (2.0 * a * b); };
  std::vector<double> vals = {f(a_lo, b_lo), f(a_lo, b_hi), f(a_hi, b_lo), f(a_hi, b_hi)};
  // Edge critical points: d f / d b = 0 at b^2 = a^2 - c^2 (a fixed), and symmetrically.
  for (double a : {a_lo, a_hi}) {
    const double b2 = a * a - c * c;
    if (b2 > 0.0 && std::sqrt(b2) > b_lo && std::sqrt(b2) < b_hi) vals.push_back(f(a, std::sqrt(b2)));
  }
  for (double b : {b_lo, b_hi}) {
    const double a2 = b * b - c * c;
    if (a2 > 0.0 && std::sqrt(a2) > a_lo && std::sqrt(a2) < a_hi) vals.push_back(f(std::sqrt(a2), b));
  }
  const double fmin = *std::min_element(vals.begin(), vals.end());
  const double fmax = *std::max_element(vals.begin(), vals.end());
  // Round-off margin on both ends: the interval must contain every true angle.
  *lo = std::max(0.0, std::acos(std::clamp(fmax, -1.0, 1.0)) - 1e-9);
  *hi = std::min(M_PI, std::acos(std::clamp(fmin, -1.0, 1.0)) + 1e-9);
}

ConflictGraph::ConflictGraph(const AbsolutePoseData& data, const PoseGeometry& geo)
    : n_(data.size()), adj_(n_, std::vector<std::uint8_t>(n_, 0)) {
  std::vector<int> degree(n_, 0);
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      double lo = 0.0, hi = M_PI;
      SubtendedAngleRange(data.points[i], data.points[j], geo.domain, &lo, &hi);
      const double theta =
          std::acos(std::clamp(geo.bearing[i].dot(geo.bearing[j]), -1.0, 1.0));
      const double tol = geo.tol_angle[i] + geo.tol_angle[j] + 1e-9;
      if (theta + tol < lo || theta - tol > hi) {
        adj_[i][j] = adj_[j][i] = 1;
        ++degree[i];
        ++degree[j];
        ++edges_;
      }
    }
  }
  degree_order_.resize(n_);
  std::iota(degree_order_.begin(), degree_order_.end(), 0);
  std::stable_sort(degree_order_.begin(), degree_order_.end(),
                   [&](int a, int b) { return degree[a] > degree[b]; });
}

int ConflictGraph::ConsensusBound(const std::vector<bnb::Fix>& state,
                                  std::vector<int>* excluded) const {
  std::vector<int> fixed_in;
  for (int i = 0; i < n_; ++i) {
    if (state[i] == bnb::Fix::Zero) fixed_in.push_back(i);
  }
  for (size_t a = 0; a < fixed_in.size(); ++a) {
    for (size_t b = a + 1; b < fixed_in.size(); ++b) {
      if (Conflict(fixed_in[a], fixed_in[b])) return -1;
    }
  }
  std::vector<int> cand;
  for (int i : degree_order_) {
    if (state[i] != bnb::Fix::Free) continue;
    bool ok = true;
    for (int k : fixed_in) {
      if (Conflict(i, k)) {
        ok = false;
        break;
      }
    }
    if (ok) {
      cand.push_back(i);
    } else if (excluded) {
      excluded->push_back(i);
    }
  }
  // Greedy clique cover of the candidates (each clique holds at most one inlier).
  std::vector<std::uint8_t> covered(cand.size(), 0);
  int cliques = 0;
  std::vector<int> clique;
  for (size_t s = 0; s < cand.size(); ++s) {
    if (covered[s]) continue;
    ++cliques;
    covered[s] = 1;
    clique.assign(1, cand[s]);
    for (size_t t = s + 1; t < cand.size(); ++t) {
      if (covered[t]) continue;
      bool all = true;
      for (int v : clique) {
        if (!Conflict(v, cand[t])) {
          all = false;
          break;
        }
      }
      if (all) {
        covered[t] = 1;
        clique.push_back(cand[t]);
      }
    }
  }
  return static_cast<int>(fixed_in.size()) + cliques;
}

std::vector<int> ConflictGraph::BoundWithEach(const std::vector<bnb::Fix>& state,
                                             std::chrono::steady_clock::time_point deadline) const {
  std::vector<int> value(n_, -1);
  std::vector<bnb::Fix> s = state;
  const int base = ConsensusBound(state, nullptr);
  for (int j = 0; j < n_; ++j) {
    if (state[j] == bnb::Fix::One) continue;
    if (state[j] == bnb::Fix::Zero) {
      value[j] = base;
      continue;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      value[j] = n_;  // valid (no match set exceeds n) and never fixes j
      continue;
    }
    s[j] = bnb::Fix::Zero;
    value[j] = ConsensusBound(s, nullptr);
    s[j] = bnb::Fix::Free;
  }
  return value;
}

}  // namespace certigeo::absolute_pose
