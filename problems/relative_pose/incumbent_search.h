// The incumbent of the certified search: RANSAC with the linear 8-point solver on bearings,
// locally optimized (refit on the inliers), scored with the common criterion (InlierSet).
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

/// Least-squares essential matrix from >= 8 matches (smallest singular vector of the stacked
/// f2' E f1 = 0 rows, projected to U diag(1,1,0) V').  False for fewer than 8 or rank < 8.
bool EightPoint(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                const std::vector<int>& idx, Eigen::Matrix3d* E);

struct RansacResult {
  RelativePoseModel model;  ///< true essential matrix (cheirality-selected R, t)
  int inliers = 0;          ///< InlierSet(data, model.E).size()
  int iterations = 0;
};

/// Local optimization in rotation space: hill-climbs the exact consensus of BestTranslation
/// (rotation_search.h) by small rotation steps from each rotation of E's decomposition; keeps
/// *model if nothing better is found.
/// Stops at `deadline` (each step costs O(N^2 log N)).
void ClimbRotations(const RelativePoseData& data, RelativePoseModel* model, int* count,
                    std::chrono::steady_clock::time_point deadline =
                        std::chrono::steady_clock::time_point::max());

/// Adaptive RANSAC (confidence 0.9999, at most max_iterations) + local optimization (refit on
/// the inliers, then ClimbRotations on the best model).
RansacResult RansacEssential(const RelativePoseData& data, std::uint64_t seed,
                             int max_iterations = 5000,
                             std::chrono::steady_clock::time_point deadline =
                                 std::chrono::steady_clock::time_point::max());

}  // namespace certigeo::relative_pose
