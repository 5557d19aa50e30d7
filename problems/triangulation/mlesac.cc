// The exhaustive MLESAC baseline of Härenstam-Nielsen et al. (CVPR 2023), Sec. 6.3: every pair of
// views gives a candidate (the two-view T relaxation, which is always tight for two views; DLT
// if that solve fails), candidates are scored by the TLS cost, and the best one is refined on its
// inliers by local least squares.  A heuristic: the result is never certified, and its only
// honest lower bound is the trivial one, 0.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "problems/triangulation/geometry.h"
#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation {

namespace {

/// Squared reprojection residual of view i and its 2x3 Jacobian; false behind the camera.
bool Residual(const TriangulationProblem& p, int i, const Eigen::Vector3d& X, Eigen::Vector2d* r,
              Eigen::Matrix<double, 2, 3>* J) {
  const Camera& cam = p.cameras[i];
  const Eigen::Vector3d h = cam.K * (cam.R * X + cam.t);
  if (!internal::ScoredDepth(h.z(), p.cheirality)) return false;
  const double iz = 1.0 / h.z();
  *r = Eigen::Vector2d(h.x() * iz, h.y() * iz) - p.observations[i];
  Eigen::Matrix<double, 2, 3> dproj;
  dproj << iz, 0.0, -h.x() * iz * iz, 0.0, iz, -h.y() * iz * iz;
  *J = dproj * cam.K * cam.R;
  return true;
}

double SumSquaredErrors(const TriangulationProblem& p, const std::vector<int>& views,
                        const Eigen::Vector3d& X) {
  double sum = 0.0;
  for (int i : views) {
    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, 3> J;
    if (!Residual(p, i, X, &r, &J)) return std::numeric_limits<double>::infinity();
    sum += r.squaredNorm();
  }
  return sum;
}

/// Levenberg-Marquardt on the sum of squared reprojection errors of `views` (the paper's Eq. 5
/// restricted to the inliers).  Only accepts steps that lower the error, so it never worsens X.
Eigen::Vector3d LevenbergMarquardtOnViews(const TriangulationProblem& p,
                                          const std::vector<int>& views, Eigen::Vector3d X) {
  double err = SumSquaredErrors(p, views, X);
  if (!std::isfinite(err) || views.size() < 2) return X;
  double lambda = 1e-3;
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i : views) {
      Eigen::Vector2d r;
      Eigen::Matrix<double, 2, 3> J;
      if (!Residual(p, i, X, &r, &J)) return X;
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix3d A = H;
      A.diagonal() *= 1.0 + lambda;
      const Eigen::Vector3d step = A.ldlt().solve(-g);
      if (!step.allFinite()) return X;
      const Eigen::Vector3d trial = X + step;
      const double trial_err = SumSquaredErrors(p, views, trial);
      if (trial_err < err) {
        const double gain = err - trial_err;
        X = trial;
        err = trial_err;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        if (gain <= 1e-12 * std::max(err, 1.0)) return X;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) return X;
  }
  return X;
}

std::vector<double> ErrorsPx(const TriangulationProblem& p, const Eigen::Vector3d& X) {
  std::vector<double> errors(p.size());
  for (int i = 0; i < p.size(); ++i) {
    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, 3> J;
    errors[i] = Residual(p, i, X, &r, &J) ? r.norm() : std::numeric_limits<double>::infinity();
  }
  return errors;
}

}  // namespace

TriangulationResult TriangulateMlesac(const TriangulationProblem& problem,
                                      const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  TriangulationResult result;
  result.relaxation_used = Relaxation::T;
  result.certified = false;
  std::string why;
  if (!problem.Validate(&why)) {
    result.status = "invalid_input";
    result.message = why;
    return result;
  }

  // The pair solves only need the two-view optimum; refinement happens once, at the end.
  SolveOptions pair_options = options;
  pair_options.refine = false;

  const int n = problem.size();
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  bool have_best = false;
  int dlt_fallbacks = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const TriangulationProblem pair = internal::ViewSubset(problem, {i, j}, Relaxation::T);
      Eigen::Vector3d X;
      const TriangulationResult two = Triangulate(pair, pair_options);
      result.sdp_iterations += two.sdp_iterations;
      const bool usable = two.status != "invalid_input" && two.status != "numerical_error" &&
                          two.point.allFinite();
      if (usable) {
        X = two.point;
      } else if (TriangulateDlt(problem, {i, j}, &X)) {
        ++dlt_fallbacks;
      } else {
        continue;
      }
      const double cost = TlsCost(problem, X);
      if (cost < best_cost) {
        best_cost = cost;
        best = X;
        have_best = true;
      }
    }
  }
  if (!have_best) {
    result.status = "numerical_error";
    result.message = "no view pair gave a candidate point";
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  // The refined candidate competes with the best pair candidate (the paper keeps whichever is
  // lower): refinement lowers the squared error on the inliers, not necessarily the TLS cost.
  std::vector<int> inliers;
  TlsCost(problem, best, &inliers);
  if (options.refine && inliers.size() >= 2) {
    const Eigen::Vector3d refined = LevenbergMarquardtOnViews(problem, inliers, best);
    const double refined_cost = TlsCost(problem, refined);
    if (refined_cost < best_cost) {
      best_cost = refined_cost;
      best = refined;
    }
  }

  result.point = best;
  result.cost = TlsCost(problem, best, &result.inliers);
  result.lower_bound = 0.0;  // a heuristic proves nothing beyond TLS >= 0
  result.gap = result.cost - result.lower_bound;
  result.errors_px = ErrorsPx(problem, best);
  result.status = "heuristic";
  result.message = "exhaustive MLESAC over " + std::to_string(n * (n - 1) / 2) + " view pairs" +
                   (dlt_fallbacks > 0 ? " (" + std::to_string(dlt_fallbacks) + " by DLT)" : "") +
                   "; not certified";
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace certigeo::triangulation
