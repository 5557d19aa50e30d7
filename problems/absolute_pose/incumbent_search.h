// certigeo::absolute_pose — the initial incumbent: P3P RANSAC (own solver, pose_fit.h) with
// adaptive stopping and local optimization.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {

struct Candidate {
  PoseModel model;
  std::vector<int> inliers;  ///< InlierSet(data, model), verified
};

struct RansacOptions {
  int max_iterations = 20000;
  int min_iterations = 200;
  double confidence = 0.9999;
  std::uint64_t seed = 0;
  const CameraCenterBall* domain = nullptr;  ///< when set, poses outside it are not accepted
  /// Sampling stops here with the best hypothesis so far (SolveAbsolutePose's time limit).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// P3P RANSAC over all matches, then LocalOptimize on the best.
Candidate RansacPose(const AbsolutePoseData& data, const RansacOptions& options);

/// Alternates reprojection refinement on the inliers and re-scoring while the consensus grows
/// (then a minimax polish, which can pull borderline matches in); never loses consensus.
/// With a domain, only poses inside it are accepted.
void LocalOptimize(const AbsolutePoseData& data, Candidate* c,
                   const CameraCenterBall* domain = nullptr);

}  // namespace certigeo::absolute_pose
