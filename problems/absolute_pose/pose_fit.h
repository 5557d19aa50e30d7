// certigeo::absolute_pose — local pose fits: minimal P3P, Kabsch, Levenberg-Marquardt on the
// reprojection error, and a minimax fit (NLopt) used by the exact leaf decision.
#pragma once

#include "problems/common/rotation.h"

#include <vector>

#include <Eigen/Core>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {

/// Poses (up to 4, positive depths) with R X_k + t parallel to bearing f_k for k = 0..2.  Own
/// numeric solver: Grunert's distance equations reduced to one unknown (u = depth2/depth1),
/// scanned on a grid and refined by bisection; then Kabsch on the three camera points.
std::vector<PoseModel> SolveP3P(const Eigen::Vector3d X[3], const Eigen::Vector3d f[3]);

/// Rigid fit P ~ R X + t (least squares, det R = +1).  False for degenerate input.
bool Kabsch(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& P,
            PoseModel* out);

/// Levenberg-Marquardt on the sum of squared reprojection errors of `idx` (starting from and
/// updating *model).  Points behind the camera stop the step that put them there.
void RefineReprojection(const AbsolutePoseData& data, const std::vector<int>& idx,
                        PoseModel* model, int iterations = 15);

/// Largest reprojection error over idx (+inf when a depth is not positive).
double MaxError(const AbsolutePoseData& data, const std::vector<int>& idx, const PoseModel& m);

/// Minimizes the largest reprojection error over idx from *model (NLopt COBYLA on a rotation
/// increment and t).  Keeps *model when no improvement.  Returns the largest error reached.
double MinimaxFit(const AbsolutePoseData& data, const std::vector<int>& idx, PoseModel* model);

/// Rotation matrix of a rotation vector.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);
/// Nearest rotation to a 3x3 matrix (problems/common/rotation.h).
using problems::ProjectToRotation;

}  // namespace certigeo::absolute_pose
