// certigeo::absolute_pose — per-match constants shared by every bound: the pixel cone A_i, the
// bearing and its angular tolerance, the camera-centre domain and the big-M constants.
//
// Domain.  Every certificate is relative to a ball B = {C : ||C - c0|| <= r} for the camera
// centre C = -R' t.  In (R, t) it is the convex constraint ||t + R c0|| <= r, exact for true
// rotations.  With it, q_i = R X_i + t = R (X_i - c0) + (t + R c0) has ||q_i|| <= D_i =
// ||X_i - c0|| + r on the whole relaxed set (||R x|| <= ||x|| on conv SO(3)), which bounds the
// pixel-cone violation: ||A_i q|| - eps q_3 <= (||A_i||_2 + eps) D_i = M_i.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {

/// The default domain (see CameraCenterBall in absolute_pose.h): centred on the bounding box of
/// the points, radius 2 half-diagonals, enlarged to hold `must_contain`
/// (the RANSAC camera centre) with a 50% margin.
CameraCenterBall DefaultDomain(const AbsolutePoseData& data,
                               const std::vector<Eigen::Vector3d>& must_contain);
/// The ball circumscribing a camera-centre box [lo, hi].
CameraCenterBall BallFromBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

/// Camera centre -R' t of a pose.
inline Eigen::Vector3d CameraCenter(const PoseModel& m) { return -m.R.transpose() * m.t; }
/// True when the pose's camera centre lies in the ball (with a relative round-off margin).
bool InDomain(const CameraCenterBall& ball, const PoseModel& m);
/// Angle in radians between two rotations.
double RotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);
/// True without a prior, else when angle(R, prior_R) <= max_rotation_deg (round-off margin).
bool SatisfiesPrior(const AbsolutePoseData& data, const Eigen::Matrix3d& R);

struct PoseGeometry {
  CameraCenterBall domain;
  std::vector<Eigen::Matrix<double, 2, 3>> A;  ///< [[1,0,-u],[0,1,-v]] K: inlier iff ||A q|| <= eps q_3
  std::vector<Eigen::Vector3d> bearing;        ///< unit K^-1 [u v 1]
  std::vector<double> tol_angle;               ///< bound on the angle between the bearing and
                                               ///< that of any pixel within epsilon
  std::vector<double> tol_cos, tol_sin;        ///< cos, sin of tol_angle (no trig per box)
  std::vector<double> dist_max;                ///< D_i = ||X_i - c0|| + r
  std::vector<double> big_m;                   ///< M_i = (||A_i|| + eps) D_i
  std::vector<double> a_norm;                  ///< ||A_i||_2
  /// Per match a: an orthonormal basis (f_a, basis1_a, basis2_a); per pair (a, k), index
  /// a * n + k: cos and sin of f_k's polar angle about f_a and its azimuth in that basis
  /// (used by the anchor bound, pose_space_bound.h).
  std::vector<Eigen::Vector3d> basis1, basis2;
  std::vector<double> pair_cos, pair_sin;
  std::vector<double> pair_azimuth_cos, pair_azimuth_sin;  ///< (no trig per box)

  PoseGeometry(const AbsolutePoseData& data, const CameraCenterBall& domain);
};

/// A linear inequality h' R g >= c on the rotation that holds for every pose (with C anywhere)
/// under which matches i and j are both inliers: R g, g = (X_i - X_j)/|X_i - X_j|, lies in the
/// cone spanned by the two tolerance cones around f_i and -f_j, so within gamma of their
/// bisector h.  Valid only when gamma < pi/2 (returns false otherwise).
struct PairCut {
  Eigen::Vector3d h, g;
  double c = 0.0;
};
bool MakePairCut(const AbsolutePoseData& data, const PoseGeometry& geo, int i, int j, PairCut* cut);

}  // namespace certigeo::absolute_pose
