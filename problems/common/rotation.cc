#include "problems/common/rotation.h"

#include <Eigen/Dense>

namespace certigeo::problems {

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace certigeo::problems
