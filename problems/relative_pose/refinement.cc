#include "problems/relative_pose/refinement.h"

#include <cmath>

#include <Eigen/Dense>
#include <nlopt.hpp>

#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/incumbent_search.h"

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
  Eigen::Matrix3d E8;
  if (EightPoint(f1, f2, inliers, &E8) && KeepsAll(data, E8, inliers)) {
    const RelativePoseModel m = SelectByCheirality(E8, f1, f2, inliers);
    const double c = SampsonCost(data, m.E, inliers);
    if (c < best_cost && KeepsAll(data, m.E, inliers)) {
      best = m;
      best_cost = c;
      improved = true;
    }
  }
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
