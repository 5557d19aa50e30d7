#include "problems/absolute_pose/pose_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlopt.hpp>

namespace certigeo::absolute_pose {

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

bool Kabsch(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& P,
            PoseModel* out) {
  if (X.size() < 3 || X.size() != P.size()) return false;
  Eigen::Vector3d mx = Eigen::Vector3d::Zero(), mp = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < X.size(); ++k) {
    mx += X[k];
    mp += P[k];
  }
  mx /= static_cast<double>(X.size());
  mp /= static_cast<double>(X.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < X.size(); ++k) H += (P[k] - mp) * (X[k] - mx).transpose();
  if (!H.allFinite() || H.norm() < 1e-14) return false;
  out->R = ProjectToRotation(H);
  out->t = mp - out->R * mx;
  return out->R.allFinite() && out->t.allFinite();
}

std::vector<PoseModel> SolveP3P(const Eigen::Vector3d X[3], const Eigen::Vector3d f[3]) {
  std::vector<PoseModel> out;
  const double d12 = (X[0] - X[1]).norm(), d13 = (X[0] - X[2]).norm(), d23 = (X[1] - X[2]).norm();
  if (d12 < 1e-12 || d13 < 1e-12 || d23 < 1e-12) return out;
  const double c12 = f[0].dot(f[1]), c13 = f[0].dot(f[2]), c23 = f[1].dot(f[2]);
  // Depths l1, l2 = u l1, l3 = v l1.  (a) fixes l1 from u, (b) gives v (two branches), and the
  // residual of (c) is scanned for sign changes.
  auto residual = [&](double u, int branch, double* l1_out, double* v_out) {
    const double den = 1.0 + u * u - 2.0 * u * c12;
    if (!(den > 1e-15)) return std::numeric_limits<double>::quiet_NaN();
    const double l1sq = d12 * d12 / den;
    const double disc = c13 * c13 - 1.0 + d13 * d13 / l1sq;
    if (disc < 0.0) return std::numeric_limits<double>::quiet_NaN();
    const double v = c13 + (branch == 0 ? 1.0 : -1.0) * std::sqrt(disc);
    if (!(v > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    *l1_out = std::sqrt(l1sq);
    *v_out = v;
    return (l1sq * (u * u + v * v - 2.0 * u * v * c23) - d23 * d23) / (d23 * d23);
  };
  constexpr int kSamples = 400;
  for (int branch = 0; branch < 2; ++branch) {
    double prev_u = 0.0, prev_r = std::numeric_limits<double>::quiet_NaN();
    for (int s = 1; s < kSamples; ++s) {
      const double u = std::tan(0.5 * M_PI * s / kSamples);
      double l1 = 0.0, v = 0.0;
      const double r = residual(u, branch, &l1, &v);
      if (std::isfinite(r) && std::isfinite(prev_r) && (r == 0.0 || (r > 0.0) != (prev_r > 0.0))) {
        double a = prev_u, b = u, ra = prev_r;
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (a + b);
          const double rm = residual(m, branch, &l1, &v);
          if (!std::isfinite(rm)) break;
          if ((rm > 0.0) == (ra > 0.0)) {
            a = m;
            ra = rm;
          } else {
            b = m;
          }
        }
        const double um = 0.5 * (a + b);
        if (std::isfinite(residual(um, branch, &l1, &v))) {
          std::vector<Eigen::Vector3d> Xs = {X[0], X[1], X[2]};
          std::vector<Eigen::Vector3d> Ps = {l1 * f[0], um * l1 * f[1], v * l1 * f[2]};
          PoseModel m;
          if (Kabsch(Xs, Ps, &m)) out.push_back(m);
        }
      }
      prev_u = u;
      prev_r = r;
    }
  }
  return out;
}

double MaxError(const AbsolutePoseData& data, const std::vector<int>& idx, const PoseModel& m) {
  double worst = 0.0;
  for (int i : idx) {
    const Eigen::Vector3d p = data.K * (m.R * data.points[i] + m.t);
    if (!(p.z() > 0.0)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (p.head<2>() / p.z() - data.pixels[i]).norm());
  }
  return worst;
}

void RefineReprojection(const AbsolutePoseData& data, const std::vector<int>& idx,
                        PoseModel* model, int iterations) {
  if (idx.size() < 3) return;
  auto cost = [&](const PoseModel& m) {
    double c = 0.0;
    for (int i : idx) {
      const Eigen::Vector3d p = data.K * (m.R * data.points[i] + m.t);
      if (!(p.z() > 0.0)) return std::numeric_limits<double>::infinity();
      c += (p.head<2>() / p.z() - data.pixels[i]).squaredNorm();
    }
    return c;
  };
  double current = cost(*model);
  if (!std::isfinite(current)) return;
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i : idx) {
      const Eigen::Vector3d q = model->R * data.points[i] + model->t;
      const Eigen::Vector3d m = data.K * q;
      const Eigen::Vector2d r = m.head<2>() / m.z() - data.pixels[i];
      Eigen::Matrix<double, 2, 3> dpi;
      dpi << 1.0 / m.z(), 0.0, -m.x() / (m.z() * m.z()), 0.0, 1.0 / m.z(), -m.y() / (m.z() * m.z());
      Eigen::Matrix<double, 3, 6> dq;
      const Eigen::Vector3d Rx = model->R * data.points[i];
      Eigen::Matrix3d skew;
      skew << 0, -Rx.z(), Rx.y(), Rx.z(), 0, -Rx.x(), -Rx.y(), Rx.x(), 0;
      dq.leftCols<3>() = -skew;  // left perturbation R <- exp(w) R
      dq.rightCols<3>() = Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 2, 6> J = dpi * data.K * dq;
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> H = JtJ;
      H.diagonal() *= (1.0 + lambda);
      const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(Jtr);
      if (!step.allFinite()) return;
      PoseModel trial;
      trial.R = ExpSO3(step.head<3>()) * model->R;
      trial.t = model->t + step.tail<3>();
      const double c = cost(trial);
      if (c < current) {
        *model = trial;
        improved = current - c > 1e-12 * (1.0 + current);
        current = c;
        lambda = std::max(1e-9, lambda * 0.3);
        if (!improved) return;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) return;
  }
}

namespace {

struct MinimaxContext {
  const AbsolutePoseData* data;
  const std::vector<int>* idx;
  PoseModel base;
};

PoseModel Decode(const MinimaxContext& ctx, const double* x) {
  PoseModel m;
  m.R = ExpSO3(Eigen::Vector3d(x[0], x[1], x[2])) * ctx.base.R;
  m.t = ctx.base.t + Eigen::Vector3d(x[3], x[4], x[5]);
  return m;
}

double Objective(unsigned, const double* x, double*, void*) { return x[6]; }

// Constraint k: squared error_k - theta^2 <= 0 (a large value when behind the camera).
void Constraints(unsigned m, double* result, unsigned, const double* x, double*, void* data) {
  const auto& ctx = *static_cast<const MinimaxContext*>(data);
  const PoseModel model = Decode(ctx, x);
  for (unsigned k = 0; k < m; ++k) {
    const int i = (*ctx.idx)[k];
    const Eigen::Vector3d p = ctx.data->K * (model.R * ctx.data->points[i] + model.t);
    result[k] = p.z() > 0.0 ? (p.head<2>() / p.z() - ctx.data->pixels[i]).squaredNorm() - x[6] * x[6]
                            : 1e12;
  }
}

}  // namespace

double MinimaxFit(const AbsolutePoseData& data, const std::vector<int>& idx, PoseModel* model) {
  const double start = MaxError(data, idx, *model);
  if (idx.empty() || !std::isfinite(start)) return start;
  MinimaxContext ctx{&data, &idx, *model};
  nlopt::opt opt(nlopt::LN_COBYLA, 7);
  const double tscale = std::max(1e-3, 0.05 * model->t.norm());
  opt.set_lower_bounds({-0.3, -0.3, -0.3, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL, 0.0});
  opt.set_min_objective(Objective, nullptr);
  opt.add_inequality_mconstraint(Constraints, &ctx, std::vector<double>(idx.size(), 1e-10));
  opt.set_initial_step({1e-3, 1e-3, 1e-3, tscale * 1e-2, tscale * 1e-2, tscale * 1e-2, 0.1 * start});
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(3000);
  std::vector<double> x = {0, 0, 0, 0, 0, 0, start};
  double value = start;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return start;  // NLopt failures are not errors here: keep the starting pose
  }
  const PoseModel candidate = Decode(ctx, x.data());
  const double reached = MaxError(data, idx, candidate);
  if (reached < start) {
    *model = candidate;
    return reached;
  }
  return start;
}

}  // namespace certigeo::absolute_pose
