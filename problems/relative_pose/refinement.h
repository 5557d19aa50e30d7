// Refinement of a certified relative pose on its inlier set: 8-point least squares on the
// inliers (projected to an essential matrix), then a local minimization (NLopt BOBYQA) of the
// summed squared Sampson error in pixels over (R, t) on the manifold.  A refined model is
// returned only if it keeps every given inlier under the criterion.
#pragma once

#include <vector>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

/// Sum of squared Sampson errors (pixels^2) of `E` over `idx`.
double SampsonCost(const RelativePoseData& data, const Eigen::Matrix3d& E, const std::vector<int>& idx);

/// Returns true and replaces *model when a refined model has a lower Sampson cost on `inliers`
/// and still has every one of them within epsilon; *model is cheirality-selected.
bool RefineOnInliers(const RelativePoseData& data, const std::vector<int>& inliers,
                     RelativePoseModel* model);

}  // namespace certigeo::relative_pose
