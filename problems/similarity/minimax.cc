#include "problems/similarity/minimax.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <nlopt.hpp>

#include "problems/similarity/relaxation.h"
#include "sdp/solver.h"

namespace certigeo::similarity {

namespace {

struct MinimaxContext {
  const SimilarityData* data;
  const std::vector<int>* idx;
  SimilarityModel base;
};

// x = (rotation vector w about the base rotation, log scale, t, theta).
SimilarityModel Decode(const MinimaxContext& ctx, const double* x) {
  SimilarityModel m;
  const Eigen::Vector3d w(x[0], x[1], x[2]);
  const double angle = w.norm();
  const Eigen::Matrix3d dR =
      angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  m.R = dR * ctx.base.R;
  m.scale = std::exp(x[3]);
  m.t = Eigen::Vector3d(x[4], x[5], x[6]);
  return m;
}

double Objective(unsigned, const double* x, double* grad, void*) {
  if (grad) return x[7];
  return x[7];
}

// Constraint k: ||r_k||^2 - theta^2 <= 0 (derivative-free algorithm: no gradient needed).
void Constraints(unsigned m, double* result, unsigned, const double* x, double*, void* data) {
  const auto& ctx = *static_cast<const MinimaxContext*>(data);
  const SimilarityModel model = Decode(ctx, x);
  for (unsigned k = 0; k < m; ++k) {
    const int i = (*ctx.idx)[k];
    result[k] = (model.Apply(ctx.data->source[i]) - ctx.data->target[i]).squaredNorm() - x[7] * x[7];
  }
}

double MaxResidual(const SimilarityData& data, const std::vector<int>& idx, const SimilarityModel& m) {
  double worst = 0.0;
  for (int i : idx) worst = std::max(worst, (m.Apply(data.source[i]) - data.target[i]).norm());
  return worst;
}

}  // namespace

double MinimaxFit(const SimilarityData& data, const std::vector<int>& idx, SimilarityModel* model) {
  const double start = MaxResidual(data, idx, *model);
  if (idx.empty()) return 0.0;
  MinimaxContext ctx{&data, &idx, *model};
  nlopt::opt opt(nlopt::LN_COBYLA, 8);
  std::vector<double> lb = {-0.5, -0.5, -0.5, std::log(data.scale_min), -HUGE_VAL, -HUGE_VAL,
                            -HUGE_VAL, 0.0};
  std::vector<double> ub = {0.5, 0.5, 0.5, std::log(data.scale_max), HUGE_VAL, HUGE_VAL,
                            HUGE_VAL, HUGE_VAL};
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(Objective, nullptr);
  opt.add_inequality_mconstraint(Constraints, &ctx, std::vector<double>(idx.size(), 1e-12));
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(4000);
  std::vector<double> x = {0, 0, 0, std::log(std::max(model->scale, data.scale_min)),
                           model->t[0], model->t[1], model->t[2], start};
  double value = start;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return start;  // keep the starting model: NLopt failures are not errors here
  }
  const SimilarityModel candidate = Decode(ctx, x.data());
  const double reached = MaxResidual(data, idx, candidate);
  if (reached < start) {
    *model = candidate;
    return reached;
  }
  return start;
}

double MinimaxLowerBound(const SimilarityData& data, const std::vector<int>& idx, bool use_lmi) {
  // min theta s.t. (theta, S u_i + t - v_i) in SOC for i in idx, alpha I4 + L(S) >= 0, scale box.
  const int theta = 13;
  sdp::ConicProblem p;
  p.A.resize(14);
  p.c = Eigen::VectorXd::Zero(14);
  p.c[theta] = 1.0;
  int block = 0;
  if (use_lmi) {
    p.cones.push_back({sdp::ConeKind::PSD, 4});
    AddOrbitopeMap(block, 0, &p.A);
    for (int d = 0; d < 4; ++d) p.A[12].Add(block, d, d, 1.0);
    ++block;
  }
  p.cones.push_back({sdp::ConeKind::Nonnegative, 2});
  p.A[12].Add(block, 0, 0, 1.0);
  p.A0.Add(block, 0, 0, data.scale_min);
  p.A[12].Add(block, 1, 1, -1.0);
  p.A0.Add(block, 1, 1, -data.scale_max);
  ++block;
  for (int i : idx) {
    p.cones.push_back({sdp::ConeKind::SecondOrder, 4});
    p.A[theta].Add(block, 0, 0, 1.0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(block, r + 1, r + 1, data.source[i][c]);
      p.A[9 + r].Add(block, r + 1, r + 1, 1.0);
      p.A0.Add(block, r + 1, r + 1, data.target[i][r]);
    }
    ++block;
  }
  p.Normalize();
  // With the LMI every optimal y is bounded, which makes the safe lower bound a proof:
  // (S, t) = 0 is feasible (0 is in alpha conv SO(3)) with theta = max |v_i|, so the optimal
  // theta* is at most that; |S_ij| <= alpha <= scale_max; one cone then bounds t:
  // |t|_inf <= theta* + scale_max |u_i| + |v_i|_inf.  Without the LMI S is bounded only through
  // the data and no y_bound is given.
  sdp::Settings settings;
  if (use_lmi) {
    double theta_max = 0.0, t_max = std::numeric_limits<double>::infinity();
    for (int i : idx) theta_max = std::max(theta_max, data.target[i].norm());
    for (int i : idx) {
      t_max = std::min(t_max, TranslationBound(data, i, theta_max));
    }
    settings.y_bound = (1.0 + 1e-6) * std::max({1.0, data.scale_max, theta_max, t_max});
  }
  const sdp::Solution sol = sdp::Solve(p, settings);
  return sol.cert.safe_lower_bound;
}

}  // namespace certigeo::similarity
