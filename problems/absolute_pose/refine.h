// certigeo::absolute_pose — refinement of a certified inlier set.
#pragma once

#include <vector>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

/// LMI-constrained least squares: min sum_i ||A_i q_i / d_i||^2 over conv SO(3) (orbitope),
/// the camera-centre ball and q_i = R X_i + t, with d_i the depths under *model (so each term is
/// the pixel error to first order); the rotation is then projected to SO(3) and the translation
/// refit.  Updates *model and returns true when the solve succeeded.
bool LmiLeastSquares(const AbsolutePoseData& data, const PoseGeometry& geo,
                     const std::vector<int>& inliers, PoseModel* model);

/// NLopt (BOBYQA) minimization of the true sum of squared reprojection errors of `inliers`.
void NloptRefine(const AbsolutePoseData& data, const std::vector<int>& inliers, PoseModel* model);

}  // namespace certigeo::absolute_pose
