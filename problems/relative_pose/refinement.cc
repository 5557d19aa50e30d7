#include "problems/relative_pose/refinement.h"

#include <cmath>

#include <Eigen/Dense>
#include <nlopt.hpp>

#include "problems/common/orbitope_map.h"
#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/incumbent_search.h"
#include "sdp/solver.h"

namespace certigeo::relative_pose {

namespace {

bool KeepsAll(const RelativePoseData& data, const Eigen::Matrix3d& E, const std::vector<int>& idx) {
  const std::vector<double> r = AlgebraicErrors(data, E);
  for (int i : idx) {
    if (!(r[i] <= data.epsilon)) return false;
  }
  return true;
}

struct LocalProblem {
  const RelativePoseData* data;
  const std::vector<int>* idx;
  Eigen::Matrix3d R0;
  Eigen::Vector3d t0, b1, b2;  // t on the sphere: normalize(t0 + a b1 + c b2)

  RelativePoseModel At(const std::vector<double>& x) const {
    const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(x[0], x[1], x[2])) * R0;
    return ModelFromPose(R, t0 + x[3] * b1 + x[4] * b2);
  }
};

double Objective(const std::vector<double>& x, std::vector<double>& grad, void* p) {
  (void)grad;  // derivative-free algorithm
  const auto* lp = static_cast<const LocalProblem*>(p);
  return SampsonCost(*lp->data, lp->At(x).E, *lp->idx);
}

}  // namespace

bool LmiLeastSquares(const RelativePoseData& data, const std::vector<int>& inliers,
                     const Eigen::Matrix3d& E0, Eigen::Matrix3d* E) {
  const int k = static_cast<int>(inliers.size());
  if (k < 8 || E0.squaredNorm() <= 0.0) return false;
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  // Variables y = (vec E row-major (9), s); minimize s.
  sdp::ConicProblem p;
  p.A.resize(10);
  p.c = Eigen::VectorXd::Zero(10);
  p.c[9] = 1.0;
  int block = 0;
  for (double sign : {1.0, -1.0}) {  // 2 I +- L(E) >= 0: E and -E in the essential hull
    p.cones.push_back({sdp::ConeKind::PSD, 4});
    problems::AddOrbitopeMap(block, 0, &p.A, sign);
    for (int d = 0; d < 4; ++d) p.A0.Add(block, d, d, -2.0);
    ++block;
  }
  p.cones.push_back({sdp::ConeKind::PSD, 6});  // ||E||_2 <= 1: [I E; E' I] >= 0
  for (int d = 0; d < 6; ++d) p.A0.Add(block, d, d, -1.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(block, r, 3 + c, 1.0);
  }
  ++block;
  // ||(f2_i' E f1_i / g_i)_i|| <= s, g_i the Sampson denominator at E0 (so each term is the
  // first-order geometric error in normalized coordinates).
  p.cones.push_back({sdp::ConeKind::SecondOrder, 1 + k});
  p.A[9].Add(block, 0, 0, 1.0);
  for (int j = 0; j < k; ++j) {
    const int i = inliers[j];
    // Sampson in normalized image coordinates x = f / f_z: |f2'E f1| / g with
    // g = sqrt(f2z^2 |(E f1)_xy|^2 + f1z^2 |(E' f2)_xy|^2).
    const Eigen::Vector3d a = E0 * f1[i], b = E0.transpose() * f2[i];
    const double g = std::sqrt(f2[i].z() * f2[i].z() * a.head<2>().squaredNorm() +
                               f1[i].z() * f1[i].z() * b.head<2>().squaredNorm());
    const double w = 1.0 / std::max(g, 1e-9);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(block, 1 + j, 1 + j, w * f2[i][r] * f1[i][c]);
    }
  }
  ++block;
  // Normalization <E0, E> = 0.9 |E0|^2: the hull holds E = 0, which fits every match; 0.9
  // leaves room (||E||_2 <= 1) for the scaled optimum when E0 is a little off.
  p.cones.push_back({sdp::ConeKind::Zero, 1});
  const Eigen::Matrix3d N = E0 / E0.norm() * std::sqrt(2.0);  // a normalized essential scale
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(block, 0, 0, N(r, c));
  }
  p.A0.Add(block, 0, 0, 0.9 * 2.0);
  p.Normalize();
  const sdp::Solution sol = sdp::Solve(p);
  if (!sdp::IsOptimal(sol.status)) return false;
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = sol.y[3 * r + c];
  }
  if (!M.allFinite() || M.norm() < 1e-9) return false;
  *E = ProjectToEssential(M);
  return true;
}

double SampsonCost(const RelativePoseData& data, const Eigen::Matrix3d& E, const std::vector<int>& idx) {
  const std::vector<double> r = SampsonErrorsPx(data, E);
  double c = 0.0;
  for (int i : idx) c += r[i] * r[i];
  return c;
}

bool RefineOnInliers(const RelativePoseData& data, const std::vector<int>& inliers,
                     RelativePoseModel* model) {
  if (inliers.size() < 5) return false;
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  RelativePoseModel best = *model;
  double best_cost = SampsonCost(data, best.E, inliers);
  bool improved = false;
  // Starting points for the local refinement: the LMI-constrained least squares (the paper's
  // refinement), and the plain 8-point fit; each kept only if it keeps every inlier.
  Eigen::Matrix3d start;
  const auto consider = [&](const Eigen::Matrix3d& E) {
    if (!KeepsAll(data, E, inliers)) return;
    const RelativePoseModel m = SelectByCheirality(E, f1, f2, inliers);
    const double c = SampsonCost(data, m.E, inliers);
    if (c < best_cost && KeepsAll(data, m.E, inliers)) {
      best = m;
      best_cost = c;
      improved = true;
    }
  };
  if (LmiLeastSquares(data, inliers, model->E, &start)) consider(start);
  if (EightPoint(f1, f2, inliers, &start)) consider(start);
  LocalProblem lp{&data, &inliers, best.R, best.t, best.t.unitOrthogonal(), Eigen::Vector3d()};
  lp.b2 = lp.t0.cross(lp.b1);
  nlopt::opt opt(nlopt::LN_BOBYQA, 5);
  opt.set_min_objective(&Objective, &lp);
  opt.set_lower_bounds(std::vector<double>(5, -0.2));
  opt.set_upper_bounds(std::vector<double>(5, 0.2));
  opt.set_initial_step(1e-3);
  opt.set_xtol_abs(1e-10);
  opt.set_maxeval(2000);
  std::vector<double> x(5, 0.0);
  double value = best_cost;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // NLopt reports roundoff-limited stops as exceptions; x holds the best point seen.
  }
  const RelativePoseModel local = lp.At(x);
  const double c = SampsonCost(data, local.E, inliers);
  if (c < best_cost && KeepsAll(data, local.E, inliers)) {
    best = SelectByCheirality(local.E, f1, f2, inliers);
    improved = true;
  }
  if (improved) *model = best;
  return improved;
}

}  // namespace certigeo::relative_pose
