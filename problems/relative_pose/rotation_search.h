// Certified maximum consensus over (R, t) by branch and bound over rotations
// (Hartley & Kahl, "Global optimization through rotation space search", IJCV 2009).
//
// Rotations are angle-axis vectors in the cube [-pi, pi]^3.  For a sub-cube of half-width h
// around R0, every R in it has |R f - R0 f| <= b = 2 sin(min(pi, sqrt(3) h) / 2) for unit f, so
//   |f2' [t]x R f1| = |(f2 x t) . R f1| <= |t . (R0 f1 x f2)| + b      (|f2 x t| <= 1).
// Hence the exact band consensus at R0 with half-widths eps + b (sphere_consensus.h) bounds the
// consensus of every (R, t) with R in the cube, and the same computation with half-width eps is a
// true solution (R0, t*) — an essential matrix — whose consensus is re-counted with InlierSet.
// Cubes whose bound cannot beat the incumbent are dropped; the search is complete when no cube
// is left, and past its node/time budget it reports the largest open bound instead.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/search_result.h"

namespace certigeo::relative_pose {

struct RotationSearchOptions {
  std::int64_t max_nodes = 0;  ///< 0 = none
  double time_limit_s = 0.0;   ///< 0 = none
  double min_half = 1e-9;      ///< cubes below this half-width are left open (never guessed)
  int num_threads = 1;         ///< cubes are bounded in parallel batches; result independent
  /// Match i must be an inlier (the exact leaf decision of a fixed inlier set); empty = none.
  std::vector<bool> required;
};

using RotationSearchResult = SearchResult;

/// The best translation for a fixed rotation (exact band sweep at half-width epsilon): a true
/// essential matrix and its consensus under InlierSet.  f1/f2 are data's bearings.
RelativePoseModel BestTranslation(const RelativePoseData& data, const std::vector<Eigen::Vector3d>& f1,
                                  const std::vector<Eigen::Vector3d>& f2, const Eigen::Matrix3d& R,
                                  int* count);

/// The bound of one cube (angle-axis centre, half-width): no (R, t) with R in the cube has more
/// than this many inliers.  Exposed for tests of bound validity.
int CubeUpperBound(const RelativePoseData& data, const Eigen::Vector3d& centre, double half);

/// Maximizes the consensus starting from `incumbent` (E is rebuilt as [t]x R from its R and t,
/// and its InlierSet count is the initial lower bound; pass the RANSAC model).  With options.required, only solutions with every required
/// match as inlier are counted.
RotationSearchResult SearchRotations(const RelativePoseData& data,
                                     const RelativePoseModel& incumbent,
                                     const RotationSearchOptions& options);

}  // namespace certigeo::relative_pose
