#include "problems/similarity/rotation_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include <Eigen/Geometry>

#include "sdp/solver.h"

namespace certigeo::similarity {

namespace {

struct Cube {
  Eigen::Vector3d centre;
  double half = 0.0;
  double bound = 0.0;  // lower bound on the minimax residual inside (from the parent)
  bool operator<(const Cube& o) const { return bound > o.bound; }  // min-heap on bound
};

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

// min theta s.t. |s R0 u_i + t - v_i| <= theta + s b |u_i|, s in range.  Returns the safe lower
// bound on theta and, through s/t, the solver's point.
double RelaxedMinimax(const SimilarityData& data, const std::vector<Eigen::Vector3d>& u,
                      const std::vector<Eigen::Vector3d>& v, const Eigen::Matrix3d& R0, double b,
                      double* s, Eigen::Vector3d* t) {
  // y = (s, t0, t1, t2, theta)
  sdp::ConicProblem p;
  p.A.resize(5);
  p.c = Eigen::VectorXd::Zero(5);
  p.c[4] = 1.0;
  p.cones.push_back({sdp::ConeKind::Nonnegative, 2});
  p.A[0].Add(0, 0, 0, 1.0);
  p.A0.Add(0, 0, 0, data.scale_min);
  p.A[0].Add(0, 1, 1, -1.0);
  p.A0.Add(0, 1, 1, -data.scale_max);
  for (size_t i = 0; i < u.size(); ++i) {
    const int blk = static_cast<int>(i) + 1;
    p.cones.push_back({sdp::ConeKind::SecondOrder, 4});
    p.A[4].Add(blk, 0, 0, 1.0);
    p.A[0].Add(blk, 0, 0, b * u[i].norm());
    const Eigen::Vector3d Ru = R0 * u[i];
    for (int r = 0; r < 3; ++r) {
      p.A[0].Add(blk, r + 1, r + 1, Ru[r]);
      p.A[1 + r].Add(blk, r + 1, r + 1, 1.0);
      p.A0.Add(blk, r + 1, r + 1, v[i][r]);
    }
  }
  p.Normalize();
  // Every optimal y is bounded, which makes the safe lower bound a proof: (s, t) = (smin, 0)
  // is feasible with theta <= max (smin |u_i| + |v_i|), so theta* is at most that; each cone
  // gives theta >= -s b |u_i| >= -smax b |u_i|; and one cone bounds t:
  // |t|_inf <= theta* + smax (1 + b) |u_i| + |v_i|_inf.
  double theta_max = 0.0, theta_min = 0.0, t_max = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < u.size(); ++i) {
    theta_max = std::max(theta_max, data.scale_min * u[i].norm() + v[i].norm());
    theta_min = std::max(theta_min, data.scale_max * b * u[i].norm());
  }
  for (size_t i = 0; i < u.size(); ++i) {
    t_max = std::min(t_max, theta_max + data.scale_max * (1.0 + b) * u[i].norm() +
                                v[i].cwiseAbs().maxCoeff());
  }
  sdp::Settings settings;
  if (std::isfinite(t_max)) {
    settings.y_bound =
        (1.0 + 1e-6) * std::max({1.0, data.scale_max, theta_max, theta_min, t_max});
  }
  const sdp::Solution sol = sdp::Solve(p, settings);
  if (sol.y.size() == 5 && sol.y.allFinite()) {
    *s = std::clamp(sol.y[0], data.scale_min, data.scale_max);
    *t = sol.y.segment<3>(1);
  }
  return sol.cert.safe_lower_bound;
}

}  // namespace

Decision DecideCommonInliers(const SimilarityData& data, const std::vector<int>& idx,
                             const RotationSearchOptions& options, SimilarityModel* witness) {
  if (idx.empty()) return Decision::Feasible;
  // Centre the sources: the rotation bound scales with |u|.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += data.source[i];
  mean /= static_cast<double>(idx.size());
  std::vector<Eigen::Vector3d> u, v;
  for (int i : idx) {
    u.push_back(data.source[i] - mean);
    v.push_back(data.target[i]);
  }
  // Every pair of the set bounds the scale (scale_bounds.h); a narrow range tightens each SOCP.
  SimilarityData narrowed = data;
  for (size_t a = 0; a < idx.size(); ++a) {
    for (size_t c = a + 1; c < idx.size(); ++c) {
      const double du = (data.source[idx[a]] - data.source[idx[c]]).norm();
      const double dv = (data.target[idx[a]] - data.target[idx[c]]).norm();
      if (du <= 1e-12) continue;
      const double slack = 1e-12 * (1.0 + dv);
      narrowed.scale_min = std::max(narrowed.scale_min, (dv - 2.0 * data.epsilon - slack) / du);
      narrowed.scale_max = std::min(narrowed.scale_max, (dv + 2.0 * data.epsilon + slack) / du);
    }
  }
  if (narrowed.scale_min > narrowed.scale_max) return Decision::Infeasible;
  std::priority_queue<Cube> queue;
  queue.push({Eigen::Vector3d::Zero(), M_PI, 0.0});
  int cubes = 0;
  while (!queue.empty()) {
    if (++cubes > options.max_cubes) return Decision::Undecided;
    if (std::chrono::steady_clock::now() >= options.deadline) return Decision::Undecided;
    const Cube cube = queue.top();
    queue.pop();
    const Eigen::Matrix3d R0 = Exp(cube.centre);
    const double b = 2.0 * std::sin(std::min(M_PI, std::sqrt(3.0) * cube.half) / 2.0);
    double s = 1.0;
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    const double lower = RelaxedMinimax(narrowed, u, v, R0, b, &s, &t);
    if (lower > data.epsilon) continue;  // no solution in this cube
    // Try the centre rotation exactly (only once the cube is small enough to be promising).
    double sc = s;
    Eigen::Vector3d tc = t;
    if (cube.half < 0.2) RelaxedMinimax(narrowed, u, v, R0, 0.0, &sc, &tc);
    SimilarityModel m;
    m.R = R0;
    m.scale = sc;
    m.t = tc - sc * (R0 * mean);  // undo the centring
    bool all_in = true;
    for (int i : idx) {
      if ((m.Apply(data.source[i]) - data.target[i]).norm() > data.epsilon) {
        all_in = false;
        break;
      }
    }
    if (all_in) {
      *witness = m;
      return Decision::Feasible;
    }
    const double h = cube.half / 2.0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d offset((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
      queue.push({cube.centre + offset, h, std::max(0.0, lower)});
    }
  }
  return Decision::Infeasible;
}

}  // namespace certigeo::similarity
