#include "problems/absolute_pose/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <nlopt.hpp>

#include "problems/absolute_pose/pose_fit.h"
#include "problems/absolute_pose/relaxation.h"
#include "sdp/solver.h"

namespace certigeo::absolute_pose {

bool LmiLeastSquares(const AbsolutePoseData& data, const PoseGeometry& geo,
                     const std::vector<int>& inliers, PoseModel* model,
                     std::chrono::steady_clock::time_point deadline) {
  if (inliers.size() < 3) return false;
  sdp::Settings settings;
  if (deadline != std::chrono::steady_clock::time_point::max()) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return false;  // optional polish: never run it past the time limit
    settings.time_limit_s = left;
  }
  // y = (R (9), t (3), tau); min tau s.t. (tau, stacked A_i q_i / d_i) in SOC.
  const int k = static_cast<int>(inliers.size());
  const int tau = 12;
  sdp::ConicProblem p;
  p.A.resize(13);
  p.c = Eigen::VectorXd::Zero(13);
  p.c[tau] = 1.0;
  p.cones = {{sdp::ConeKind::PSD, 4}, {sdp::ConeKind::SecondOrder, 4},
             {sdp::ConeKind::SecondOrder, 1 + 2 * k}};
  AddRotationOrbitope(0, 0, &p.A);
  for (int d = 0; d < 4; ++d) p.A0.Add(0, d, d, -1.0);
  p.A0.Add(1, 0, 0, -geo.domain.radius);
  for (int r = 0; r < 3; ++r) {
    p.A[9 + r].Add(1, r + 1, r + 1, 1.0);
    for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(1, r + 1, r + 1, geo.domain.center[c]);
  }
  p.A[tau].Add(2, 0, 0, 1.0);
  for (int q = 0; q < k; ++q) {
    const int i = inliers[q];
    const double depth = (model->R * data.points[i] + model->t).z();
    if (!(depth > 0.0)) return false;
    const Eigen::Matrix<double, 2, 3> Ai = geo.A[i] / depth;
    for (int a = 0; a < 2; ++a) {
      const int row = 1 + 2 * q + a;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(2, row, row, Ai(a, r) * data.points[i][c]);
        p.A[9 + r].Add(2, row, row, Ai(a, r));
      }
    }
  }
  p.Normalize();
  const sdp::Solution sol = sdp::Solve(p, settings);
  if (!sdp::IsOptimal(sol.status) || sol.y.size() != 13 || !sol.y.allFinite()) return false;
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = sol.y[3 * r + c];
  }
  PoseModel out;
  out.R = ProjectToRotation(R);
  out.t = sol.y.segment<3>(9);
  RefineReprojection(data, inliers, &out);
  if (!out.R.allFinite() || !out.t.allFinite()) return false;
  *model = out;
  return true;
}

namespace {

struct RefineContext {
  const AbsolutePoseData* data;
  const std::vector<int>* idx;
  PoseModel base;
};

double SquaredErrors(unsigned, const double* x, double*, void* ptr) {
  const auto& ctx = *static_cast<const RefineContext*>(ptr);
  PoseModel m;
  m.R = ExpSO3(Eigen::Vector3d(x[0], x[1], x[2])) * ctx.base.R;
  m.t = ctx.base.t + Eigen::Vector3d(x[3], x[4], x[5]);
  double c = 0.0;
  for (int i : *ctx.idx) {
    const Eigen::Vector3d p = ctx.data->K * (m.R * ctx.data->points[i] + m.t);
    if (!(p.z() > 0.0)) return 1e30;
    c += (p.head<2>() / p.z() - ctx.data->pixels[i]).squaredNorm();
  }
  return c;
}

}  // namespace

void NloptRefine(const AbsolutePoseData& data, const std::vector<int>& inliers, PoseModel* model,
                 std::chrono::steady_clock::time_point deadline) {
  if (inliers.size() < 3) return;
  RefineContext ctx{&data, &inliers, *model};
  nlopt::opt opt(nlopt::LN_BOBYQA, 6);
  opt.set_min_objective(SquaredErrors, &ctx);
  const double ts = std::max(1e-4, 1e-3 * model->t.norm());
  opt.set_initial_step({1e-4, 1e-4, 1e-4, ts, ts, ts});
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_rel(1e-14);
  opt.set_maxeval(2000);
  if (deadline != std::chrono::steady_clock::time_point::max()) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    opt.set_maxtime(std::max(0.05, left));
  }
  std::vector<double> x(6, 0.0);
  const double start = SquaredErrors(6, x.data(), nullptr, &ctx);
  double value = start;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return;  // keep the input pose
  }
  if (value < start) {
    model->R = ExpSO3(Eigen::Vector3d(x[0], x[1], x[2])) * ctx.base.R;
    model->t = ctx.base.t + Eigen::Vector3d(x[3], x[4], x[5]);
  }
}

}  // namespace certigeo::absolute_pose
