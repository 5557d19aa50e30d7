#include "problems/similarity/solve_similarity.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "bnb/branch_and_bound.h"
#include "problems/similarity/incumbent_search.h"
#include "sdp/solver.h"

namespace certigeo::similarity {

bool RefineOnInliers(const SimilarityData& data, const std::vector<int>& inliers,
                     SimilarityModel* out, double* relaxed_cost) {
  if (inliers.size() < 3) return false;
  const int k = static_cast<int>(inliers.size());
  // sum_i ||S u_i + t - v_i||^2 = y'Qy - 2b'y + c in y = (S row-major, t).  Written through
  // an eigen-factor of the 12x12 Gram matrix Q, the cone has dimension 13 for any number of
  // inliers (one row per point would make a (1+3k)-dimensional cone, dense in the solver):
  //   cost(y) = ||F y - g||^2 + rest,  F = sqrt(L) V', g = F Q^+ b,  rest = cost(Q^+ b).
  Eigen::Matrix<double, 12, 12> Q = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> b = Eigen::Matrix<double, 12, 1>::Zero();
  for (int i : inliers) {
    Eigen::Matrix<double, 3, 12> A = Eigen::Matrix<double, 3, 12>::Zero();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) A(r, 3 * r + c) = data.source[i][c];
      A(r, 9 + r) = 1.0;
    }
    Q.noalias() += A.transpose() * A;
    b.noalias() += A.transpose() * data.target[i];
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(Q);
  const double floor = 1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff());
  Eigen::Matrix<double, 12, 12> F = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 12> Qpinv = Eigen::Matrix<double, 12, 12>::Zero();
  for (int e = 0; e < 12; ++e) {
    const double lambda = eig.eigenvalues()[e];
    if (lambda <= floor) continue;
    F.row(e) = std::sqrt(lambda) * eig.eigenvectors().col(e).transpose();
    Qpinv += eig.eigenvectors().col(e) * eig.eigenvectors().col(e).transpose() / lambda;
  }
  const Eigen::Matrix<double, 12, 1> y_ls = Qpinv * b;
  const Eigen::Matrix<double, 12, 1> g = F * y_ls;
  double rest = 0.0;  // the unconstrained least-squares residual, summed directly (stable)
  for (int i : inliers) {
    const Eigen::Vector3d& u = data.source[i];
    for (int r = 0; r < 3; ++r) {
      const double pred = y_ls[3 * r] * u[0] + y_ls[3 * r + 1] * u[1] + y_ls[3 * r + 2] * u[2] +
                          y_ls[9 + r];
      rest += (pred - data.target[i][r]) * (pred - data.target[i][r]);
    }
  }
  // min tau s.t. (tau, F y - g) in SOC, alpha I4 + L(S) >= 0, scale range.
  const int tau = 13;
  sdp::ConicProblem p;
  p.A.resize(14);
  p.c = Eigen::VectorXd::Zero(14);
  p.c[tau] = 1.0;
  p.cones = {{sdp::ConeKind::PSD, 4}, {sdp::ConeKind::Nonnegative, 2},
             {sdp::ConeKind::SecondOrder, 13}};
  AddOrbitopeMap(0, 0, &p.A);
  for (int d = 0; d < 4; ++d) p.A[12].Add(0, d, d, 1.0);
  p.A[12].Add(1, 0, 0, 1.0);
  p.A0.Add(1, 0, 0, data.scale_min);
  p.A[12].Add(1, 1, 1, -1.0);
  p.A0.Add(1, 1, 1, -data.scale_max);
  p.A[tau].Add(2, 0, 0, 1.0);
  for (int e = 0; e < 12; ++e) {
    const int row = 1 + e;
    for (int v = 0; v < 12; ++v) {
      if (F(e, v) != 0.0) p.A[v].Add(2, row, row, F(e, v));
    }
    p.A0.Add(2, row, row, g[e]);
  }
  p.Normalize();
  const sdp::Solution sol = sdp::Solve(p);
  if (!sdp::IsOptimal(sol.status)) return false;
  Eigen::Matrix3d S;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) S(r, c) = sol.y[3 * r + c];
  }
  *out = ProjectToSimilarity(S, Eigen::Vector3d(sol.y[9], sol.y[10], sol.y[11]), data.scale_min,
                             data.scale_max);
  if (relaxed_cost) {
    const double norm_lb = std::max(0.0, sol.cert.safe_lower_bound);
    *relaxed_cost = norm_lb * norm_lb + rest;
  }
  // Re-centre the translation for the projected S (least squares given s R).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : inliers) mean += data.target[i] - out->scale * (out->R * data.source[i]);
  out->t = mean / static_cast<double>(k);
  auto cost = [&](const SimilarityModel& m) {
    double c = 0.0;
    for (int i : inliers) c += (m.Apply(data.source[i]) - data.target[i]).squaredNorm();
    return c;
  };
  SimilarityModel closed_form;
  if (FitSimilarity(data, inliers, &closed_form) && cost(closed_form) < cost(*out)) {
    *out = closed_form;
  }
  return true;
}

namespace {

bool KeepsAll(const SimilarityData& data, const SimilarityModel& m, const std::vector<int>& in) {
  for (int i : in) {
    if ((m.Apply(data.source[i]) - data.target[i]).norm() > data.epsilon) return false;
  }
  return true;
}

}  // namespace

SolveResult SolveSimilarity(const SimilarityData& data, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SolveResult res;
  std::string why;
  if (!data.Validate(&why)) {
    res.status = "invalid_input";
    res.message = why;
    return res;
  }
  const int n = data.size();
  // Incumbent: plain RANSAC, then the scale-guided search; keep the larger consensus.
  RansacOptions ro;
  ro.seed = options.seed;
  // The time limit covers everything: incumbent search, preprocessing and the search.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      options.time_limit_s > 0.0
          ? start + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(options.time_limit_s))
          : Clock::time_point::max();
  ModuleOptions module_options = options.module;
  module_options.deadline = deadline;
  SimilarityModule module(data, module_options);  // builds the pairwise tables once
  Candidate best = RansacSimilarity(data, ro);
  {
    const std::vector<std::uint8_t> all(n, 1);
    Candidate guided =
        GuidedSearch(data, module.scale_bounds(), all, 32, 64, options.seed + 1, deadline);
    if (guided.inliers.size() > best.inliers.size()) best = std::move(guided);
  }
  res.ransac_inliers = static_cast<int>(best.inliers.size());

  std::optional<bnb::Incumbent<SimilarityModel>> initial;
  if (!best.inliers.empty()) {
    bnb::Incumbent<SimilarityModel> inc;
    inc.model = best.model;
    inc.assignment.assign(n, 1);
    for (int i : best.inliers) inc.assignment[i] = 0;
    inc.objective = n - static_cast<double>(best.inliers.size());
    initial = std::move(inc);
  }
  bnb::Options bo;
  if (options.time_limit_s > 0.0) {
    const double used = std::chrono::duration<double>(Clock::now() - start).count();
    bo.time_limit_s = std::max(1e-3, options.time_limit_s - used);
  }
  bo.num_threads = options.num_threads;
  bo.max_nodes = options.max_nodes;
  const bnb::Report<SimilarityModel> report = bnb::Solve(module, bo, initial);
  res.bnb_status = report.status;
  res.nodes = report.stats.nodes_explored;
  res.preprocess_fixings = static_cast<int>(report.stats.fixings_preprocess);
  res.sdp_solves = module.sdp_solves();
  res.sdp_failures = module.sdp_failures();
  res.upper_bound = std::isfinite(report.lower_bound)
                        ? n - static_cast<int>(std::ceil(report.lower_bound - 1e-9))
                        : n;
  if (report.incumbent) {
    res.certified_model = report.incumbent->model;
    res.inliers = InlierSet(data, res.certified_model);
  }
  res.num_inliers = static_cast<int>(res.inliers.size());
  res.model = res.certified_model;
  if (options.refine && res.num_inliers >= 3) {
    SimilarityModel refined;
    if (RefineOnInliers(data, res.inliers, &refined) && KeepsAll(data, refined, res.inliers)) {
      res.model = refined;
    }
  }
  // The final model's inlier set can only grow past the certified one if the bound allows it.
  res.inliers = InlierSet(data, res.model);
  res.num_inliers = static_cast<int>(res.inliers.size());
  res.residuals = Residuals(data, res.model);
  const bool closed = report.IsOptimal() && res.num_inliers == res.upper_bound;
  res.status = closed ? "optimal" : bnb::StatusKey(report.status);
  if (res.num_inliers > res.upper_bound) {
    // A true similarity beat the "proven" maximum: some bound was wrong.  Never certify that.
    res.status = "numerical_trouble";
    res.message = "the final model has more inliers than the proven bound";
  } else if (!closed && report.IsOptimal()) {
    res.status = "numerical_trouble";
    res.message = "search closed but the final inlier set does not reach the bound";
  }
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace certigeo::similarity
