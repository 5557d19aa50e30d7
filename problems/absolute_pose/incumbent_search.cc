#include "problems/absolute_pose/incumbent_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "problems/absolute_pose/pose_fit.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

namespace {

bool Accept(const CameraCenterBall* domain, const PoseModel& m) {
  return m.R.allFinite() && m.t.allFinite() && (!domain || InDomain(*domain, m));
}

bool AcceptWithPrior(const AbsolutePoseData& data, const CameraCenterBall* domain,
                     const PoseModel& m) {
  return Accept(domain, m) && SatisfiesPrior(data, m.R);
}

}  // namespace

void LocalOptimize(const AbsolutePoseData& data, Candidate* c, const CameraCenterBall* domain) {
  for (int round = 0; round < 6; ++round) {
    if (c->inliers.size() < 3) return;
    Candidate next = *c;
    RefineReprojection(data, next.inliers, &next.model);
    next.inliers = InlierSet(data, next.model);
    if (!AcceptWithPrior(data, domain, next.model) || next.inliers.size() <= c->inliers.size()) break;
    *c = std::move(next);
  }
  // Minimax on the inliers, then one more look at the consensus.
  Candidate polished = *c;
  MinimaxFit(data, polished.inliers, &polished.model);
  polished.inliers = InlierSet(data, polished.model);
  if (AcceptWithPrior(data, domain, polished.model) && polished.inliers.size() > c->inliers.size()) {
    *c = std::move(polished);
  }
}

Candidate RansacPose(const AbsolutePoseData& data, const RansacOptions& options) {
  const int n = data.size();
  Candidate best;
  if (n < 3) return best;
  const Eigen::Matrix3d Kinv = data.K.inverse();
  std::vector<Eigen::Vector3d> bearing(n);
  for (int i = 0; i < n; ++i) bearing[i] = (Kinv * data.pixels[i].homogeneous()).normalized();
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int needed = options.max_iterations;
  for (int it = 0; it < std::min(needed, options.max_iterations); ++it) {
    if (std::chrono::steady_clock::now() > options.deadline) break;
    int s[3] = {pick(rng), pick(rng), pick(rng)};
    if (s[0] == s[1] || s[0] == s[2] || s[1] == s[2]) continue;
    const Eigen::Vector3d X[3] = {data.points[s[0]], data.points[s[1]], data.points[s[2]]};
    const Eigen::Vector3d f[3] = {bearing[s[0]], bearing[s[1]], bearing[s[2]]};
    for (const PoseModel& m : SolveP3P(X, f)) {
      if (!AcceptWithPrior(data, options.domain, m)) continue;
      std::vector<int> in = InlierSet(data, m);
      if (in.size() <= best.inliers.size()) continue;
      best.model = m;
      best.inliers = std::move(in);
      LocalOptimize(data, &best, options.domain);
      const double w = static_cast<double>(best.inliers.size()) / n;
      const double p_good = std::max(1e-12, w * w * w);
      needed = p_good >= 1.0 ? options.min_iterations
                             : static_cast<int>(std::ceil(std::log(1.0 - options.confidence) /
                                                          std::log(1.0 - p_good)));
      needed = std::max(needed, options.min_iterations);
    }
  }
  return best;
}

}  // namespace certigeo::absolute_pose
