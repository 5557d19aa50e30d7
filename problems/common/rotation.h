// Rotation helpers shared by the problem modules.
#pragma once

#include <Eigen/Core>

namespace certigeo::problems {

/// Nearest rotation to a 3x3 matrix (polar decomposition, det +1).
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M);

}  // namespace certigeo::problems
