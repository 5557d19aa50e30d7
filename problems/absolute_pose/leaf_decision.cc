#include "problems/absolute_pose/leaf_decision.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include <Eigen/Dense>

#include "problems/absolute_pose/pose_fit.h"
#include "problems/absolute_pose/pose_space_bound.h"
#include "sdp/solver.h"

namespace certigeo::absolute_pose {

namespace {

bool IsWitness(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& idx,
               const PoseModel& m) {
  if (!m.R.allFinite() || !m.t.allFinite() || !InDomain(geo.domain, m) ||
      !SatisfiesPrior(data, m.R)) {
    return false;
  }
  const std::vector<int> in = InlierSet(data, m);
  return std::includes(in.begin(), in.end(), idx.begin(), idx.end());
}

bool Polish(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& idx,
            PoseModel m, PoseModel* witness) {
  if (IsWitness(data, geo, idx, m)) {
    *witness = m;
    return true;
  }
  RefineReprojection(data, idx, &m);
  if (IsWitness(data, geo, idx, m)) {
    *witness = m;
    return true;
  }
  if (MinimaxFit(data, idx, &m) <= data.epsilon && IsWitness(data, geo, idx, m)) {
    *witness = m;
    return true;
  }
  return false;
}

// min s over (C, s): C in the ball and, per match, either the circular cone of half-angle
// beta_i around R_c' f_i (exact = false) or the exact pixel cone under R_c (exact = true),
// each relaxed by s.  Returns the safe lower bound on s; *C gets the solver's point.
double CubeSocp(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& idx,
                const Eigen::Matrix3d& Rc, double spread, bool exact, Eigen::Vector3d* C,
                int* used) {
  sdp::ConicProblem p;
  p.A.resize(4);
  p.c = Eigen::VectorXd::Zero(4);
  p.c[3] = 1.0;
  p.cones.push_back({sdp::ConeKind::SecondOrder, 4});
  p.A0.Add(0, 0, 0, -geo.domain.radius);
  for (int r = 0; r < 3; ++r) {
    p.A[r].Add(0, r + 1, r + 1, 1.0);
    p.A0.Add(0, r + 1, r + 1, geo.domain.center[r]);
  }
  // The slack also gets an upper bound so that the problem stays bounded when no cone binds.
  p.cones.push_back({sdp::ConeKind::Nonnegative, 1});
  p.A[3].Add(1, 0, 0, -1.0);
  p.A0.Add(1, 0, 0, -1e6);
  *used = 0;
  int block = 2;
  // Bound on |y|_inf at every optimum, for the solver's y_bound (then the safe lower bound is
  // a proof): |C|_inf <= |c0|_inf + r from the ball; each cone below gives
  // s >= -k_i |X_i - C| >= -k_i (|X_i| + |c0| + r) with k_i = eps or tan(beta_i); and s* is at
  // most the s that C = c0 needs (evaluated after the loop), or the cap 1e6.
  const double reach = geo.domain.center.norm() + geo.domain.radius;
  double y_bound = geo.domain.center.cwiseAbs().maxCoeff() + geo.domain.radius;
  for (int i : idx) {
    const Eigen::Vector3d& X = data.points[i];
    if (exact) {
      y_bound = std::max(y_bound, data.epsilon * (X.norm() + reach));
      // (eps e3'R_c (X - C) + s, A R_c (X - C)) in SOC(3).
      const Eigen::Matrix<double, 2, 3> AR = geo.A[i] * Rc;
      const Eigen::RowVector3d e3R = Rc.row(2);
      p.cones.push_back({sdp::ConeKind::SecondOrder, 3});
      for (int c = 0; c < 3; ++c) {
        p.A[c].Add(block, 0, 0, -data.epsilon * e3R[c]);
        p.A[c].Add(block, 1, 1, -AR(0, c));
        p.A[c].Add(block, 2, 2, -AR(1, c));
      }
      p.A[3].Add(block, 0, 0, 1.0);
      p.A0.Add(block, 0, 0, -data.epsilon * e3R.dot(X));
      p.A0.Add(block, 1, 1, -AR.row(0).dot(X));
      p.A0.Add(block, 2, 2, -AR.row(1).dot(X));
    } else {
      const double beta = geo.tol_angle[i] + spread;
      if (!(beta < 0.5 * M_PI - 1e-6)) continue;  // no information at this size
      const Eigen::Vector3d w = Rc.transpose() * geo.bearing[i];
      Eigen::Vector3d e1 = w.unitOrthogonal();
      Eigen::Vector3d e2 = w.cross(e1);
      const double tb = std::tan(beta);
      y_bound = std::max(y_bound, tb * (X.norm() + reach));
      p.cones.push_back({sdp::ConeKind::SecondOrder, 3});
      for (int c = 0; c < 3; ++c) {
        p.A[c].Add(block, 0, 0, -tb * w[c]);
        p.A[c].Add(block, 1, 1, -e1[c]);
        p.A[c].Add(block, 2, 2, -e2[c]);
      }
      p.A[3].Add(block, 0, 0, 1.0);
      p.A0.Add(block, 0, 0, -tb * w.dot(X));
      p.A0.Add(block, 1, 1, -e1.dot(X));
      p.A0.Add(block, 2, 2, -e2.dot(X));
    }
    ++block;
    ++*used;
  }
  if (*used == 0) return -HUGE_VAL;
  p.Normalize();
  {
    // s needed by the feasible C = c0: per cone, |z_1:| - z_0 at y = (c0, 0).
    sdp::BlockMatrix Z = sdp::BlockMatrix::Zeros(p.cones);
    sdp::AddTo(p.cones, p.A0, -1.0, &Z);
    for (int r = 0; r < 3; ++r) sdp::AddTo(p.cones, p.A[r], geo.domain.center[r], &Z);
    double s_needed = 0.0;
    for (int k = 2; k < block; ++k) {
      const Eigen::VectorXd z = Z.blocks[k].col(0);
      s_needed = std::max(s_needed, z.tail(z.size() - 1).norm() - z[0]);
    }
    y_bound = std::max(y_bound, std::min(1e6, s_needed));
  }
  sdp::Settings settings;
  settings.y_bound = (1.0 + 1e-6) * y_bound + 1e-12;
  const sdp::Solution sol = sdp::Solve(p, settings);
  if (sol.y.size() == 4 && sol.y.allFinite()) *C = sol.y.head<3>();
  return sol.cert.safe_lower_bound;
}

struct Cube {
  Eigen::Vector3d centre;
  double half = 0.0;
  double bound = 0.0;
  bool operator<(const Cube& o) const { return bound > o.bound; }  // min-heap on bound
};

}  // namespace

bool FindWitness(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& idx,
                 const std::vector<PoseModel>& hints, PoseModel* witness) {
  for (const PoseModel& h : hints) {
    if (Polish(data, geo, idx, h, witness)) return true;
  }
  if (idx.size() < 3) return false;
  // P3P on a few spread-out triples of the set.
  const int k = static_cast<int>(idx.size());
  for (int trial = 0; trial < std::min(6, k); ++trial) {
    const int a = idx[trial % k], b = idx[(trial + k / 3) % k], c = idx[(trial + 2 * k / 3) % k];
    if (a == b || a == c || b == c) continue;
    const Eigen::Vector3d X[3] = {data.points[a], data.points[b], data.points[c]};
    const Eigen::Vector3d f[3] = {geo.bearing[a], geo.bearing[b], geo.bearing[c]};
    for (const PoseModel& m : SolveP3P(X, f)) {
      if (MaxError(data, {a, b, c}, m) > 10.0 * data.epsilon + 1.0) continue;
      if (Polish(data, geo, idx, m, witness)) return true;
    }
  }
  return false;
}

Decision DecideInliers(const AbsolutePoseData& data, const PoseGeometry& geo,
                       const std::vector<int>& idx, const std::vector<PoseModel>& hints,
                       int max_cubes, PoseModel* witness, LeafStats* stats,
                       std::chrono::steady_clock::time_point deadline) {
  LeafStats local;
  if (!stats) stats = &local;
  if (FindWitness(data, geo, idx, hints, witness)) return Decision::Feasible;
  // The camera-centre search with every match of idx required (pose_space_bound.h) decides
  // most sets quickly; the rotation search below is the fallback.
  {
    std::vector<bnb::Fix> state(data.size(), bnb::Fix::One);
    for (int i : idx) state[i] = bnb::Fix::Zero;
    const int target = static_cast<int>(idx.size()) - 1;
    const PoseSpaceResult ps =
        PoseSpaceBound(data, geo, state, target, 50L * max_cubes, deadline);
    stats->cubes += ps.boxes / 50;
    if (ps.best && Polish(data, geo, idx, *ps.best, witness)) return Decision::Feasible;
    if (ps.complete && ps.upper_bound <= target) return Decision::Infeasible;
  }
  const double scale = 1.0 + geo.domain.radius + geo.domain.center.norm();
  std::priority_queue<Cube> queue;
  queue.push({Eigen::Vector3d::Zero(), M_PI, -HUGE_VAL});
  while (!queue.empty()) {
    if (++stats->cubes > max_cubes) return Decision::Undecided;
    // Every cube: each costs an SOCP over idx, too much to check only every 64 at large sizes.
    if (std::chrono::steady_clock::now() > deadline) {
      return Decision::Undecided;
    }
    const Cube cube = queue.top();
    queue.pop();
    // Rotation vectors longer than pi repeat rotations already covered.
    if (cube.centre.norm() - std::sqrt(3.0) * cube.half > M_PI) continue;
    const Eigen::Matrix3d Rc = ExpSO3(cube.centre);
    const double spread = std::sqrt(3.0) * cube.half * (1.0 + 1e-9) + 1e-12;
    if (data.prior_R && data.max_rotation_deg < 180.0 &&
        RotationAngle(*data.prior_R, Rc) > data.max_rotation_deg * M_PI / 180.0 + spread) {
      continue;  // the whole cube violates the rotation prior
    }
    Eigen::Vector3d C = geo.domain.center;
    int used = 0;
    const double lower = CubeSocp(data, geo, idx, Rc, spread, false, &C, &used);
    if (used > 0) ++stats->socp_solves;
    if (lower > 1e-9 * scale) continue;  // no pose in this cube
    PoseModel m;
    m.R = Rc;
    m.t = -Rc * C;
    if (IsWitness(data, geo, idx, m)) {
      *witness = m;
      return Decision::Feasible;
    }
    if (cube.half < 0.05) {
      Eigen::Vector3d Ce = C;
      int used_exact = 0;
      const double s = CubeSocp(data, geo, idx, Rc, 0.0, true, &Ce, &used_exact);
      ++stats->socp_solves;
      m.t = -Rc * Ce;
      if (s <= 0.0 && Polish(data, geo, idx, m, witness)) return Decision::Feasible;
    }
    const double h = cube.half / 2.0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d offset((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
      queue.push({cube.centre + offset, h, lower});
    }
  }
  return Decision::Infeasible;
}

}  // namespace certigeo::absolute_pose
