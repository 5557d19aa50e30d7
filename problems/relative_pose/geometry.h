// Two-view geometry helpers of relative_pose: essential matrices from poses and back (with the
// cheirality check), rotations from angle-axis vectors, and the degeneracy test of Validate.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

/// [v]x, so that Skew(a) * b = a x b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);
/// exp([r]x): rotation by |r| radians about r / |r|.
Eigen::Matrix3d RotationFromAngleAxis(const Eigen::Vector3d& r);
/// #{i : |f2_i' E f1_i| <= epsilon}: InlierSet's count on bearings already computed (InlierSet
/// recomputes them from the pixels on every call).
int CountInliers(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                 const Eigen::Matrix3d& E, double epsilon);
/// E = [t]x R with t normalized (t must be nonzero).
RelativePoseModel ModelFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
/// Nearest matrix of the form U diag(1,1,0) V' (Frobenius), i.e. a normalized essential matrix.
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M);
/// The four (R, t) with [t]x R proportional to E (|t| = 1), E of rank >= 2.
std::array<RelativePoseModel, 4> DecomposeEssential(const Eigen::Matrix3d& E);
/// Number of matches in `idx` whose midpoint triangulation with X2 = R X1 + t lies in front of
/// both cameras.
int CountInFront(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                 const std::vector<int>& idx, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
/// The decomposition of E with the most of `idx` in front of both cameras (ties: first).
RelativePoseModel SelectByCheirality(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector3d>& f1,
                                     const std::vector<Eigen::Vector3d>& f2,
                                     const std::vector<int>& idx);
/// Empty when the matches can determine E; otherwise why not: all bearings identical in one
/// view; zero parallax (one rotation R has |R f1 x f2| <= epsilon for every match, so every t
/// satisfies the criterion: t undetermined); or one homography maps every f1 to within
/// epsilon / 2 radians of f2 (a planar scene, or nearly so: E is not unique).
std::string DegeneracyReason(const std::vector<Eigen::Vector3d>& f1,
                             const std::vector<Eigen::Vector3d>& f2, double epsilon);

}  // namespace certigeo::relative_pose
