// certigeo::absolute_pose — refinement of a certified inlier set.
#pragma once

#include <chrono>
#include <vector>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

/// LMI-constrained least squares: min sum_i ||A_i q_i / d_i||^2 over conv SO(3) (orbitope),
/// the camera-centre ball and q_i = R X_i + t, with d_i the depths under *model (so each term is
/// the pixel error to first order); the rotation is then projected to SO(3) and the translation
/// refit.  Updates *model and returns true when the solve succeeded; false (model unchanged)
/// when `deadline` has passed before or during the solve.
bool LmiLeastSquares(const AbsolutePoseData& data, const PoseGeometry& geo,
                     const std::vector<int>& inliers, PoseModel* model,
                     std::chrono::steady_clock::time_point deadline =
                         std::chrono::steady_clock::time_point::max());

/// NLopt (BOBYQA) minimization of the true sum of squared reprojection errors of `inliers`
/// (at most 2000 evaluations; past `deadline` it gets 50 ms, enough for that at ~1000 inliers).
void NloptRefine(const AbsolutePoseData& data, const std::vector<int>& inliers, PoseModel* model,
                 std::chrono::steady_clock::time_point deadline =
                     std::chrono::steady_clock::time_point::max());

}  // namespace certigeo::absolute_pose
