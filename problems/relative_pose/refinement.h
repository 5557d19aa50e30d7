// Refinement of a certified relative pose on its inlier set: LMI-constrained least squares on
// the inliers (the paper's refinement; the 8-point fit as a second start), projected to an
// essential matrix, then a local minimization (NLopt BOBYQA) of the summed squared Sampson error
// in pixels over (R, t) on the manifold.  A refined model is returned only if it keeps every
// given inlier under the criterion.
#pragma once

#include <vector>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

/// LMI-constrained least squares: min sum_i (f2_i' E f1_i / g_i)^2 over the convex hull of
/// normalized essential matrices (2 I4 +- L(E) >= 0, ||E||_2 <= 1; Eq. 27 of the paper) with the
/// normalization <N0, E> = 1.8 (N0: E0 scaled to |N0|_F^2 = 2), g_i the Sampson denominator at
/// E0.  *E: the solution
/// projected to U diag(1,1,0) V'.  False with fewer than 8 inliers or if the SDP fails.
bool LmiLeastSquares(const RelativePoseData& data, const std::vector<int>& inliers,
                     const Eigen::Matrix3d& E0, Eigen::Matrix3d* E);

/// Sum of squared Sampson errors (pixels^2) of `E` over `idx`.
double SampsonCost(const RelativePoseData& data, const Eigen::Matrix3d& E, const std::vector<int>& idx);

/// Returns true and replaces *model when a refined model has a lower Sampson cost on `inliers`
/// and still has every one of them within epsilon; *model is cheirality-selected.
bool RefineOnInliers(const RelativePoseData& data, const std::vector<int>& inliers,
                     RelativePoseModel* model);

}  // namespace certigeo::relative_pose
