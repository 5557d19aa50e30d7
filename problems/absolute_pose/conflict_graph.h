// certigeo::absolute_pose — pairs of matches that cannot both be inliers for any camera centre
// in the domain, and the clique-cover bound they give.
//
// For inliers i, j seen from C, the angle X_i C X_j equals the angle between the two camera
// rays, which lie within tol_i, tol_j of the observed bearings: it is theta_ij +- (tol_i +
// tol_j).  Over the ball, with a = |X_i - C| in [a_lo, a_hi], b likewise, and c = |X_i - X_j|,
// cos(angle) = (a^2 + b^2 - c^2) / (2ab) ranges (relaxing the coupling of a and b) over the
// extrema of that function on the box, which are at its corners or at the edge critical points.
// Disjoint intervals mean a conflict.  (A ball containing X_i or X_j gives no information.)
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "bnb/node.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

class ConflictGraph {
 public:
  ConflictGraph(const AbsolutePoseData& data, const PoseGeometry& geo);

  bool Conflict(int i, int j) const { return adj_[i][j] != 0; }
  std::int64_t num_edges() const { return edges_; }

  /// Upper bound on the number of inliers among the non-outlier matches of `state` (Zero =
  /// inlier, One = outlier): fixed inliers count once each, free matches that conflict with a
  /// fixed inlier are excluded, and the rest are covered greedily by cliques of the conflict
  /// graph (at most one inlier per clique).  -1 when two fixed inliers conflict.
  /// `excluded`, if given, receives the free matches that conflict with a fixed inlier.
  int ConsensusBound(const std::vector<bnb::Fix>& state, std::vector<int>* excluded) const;

  /// Per free match j: a bound on the consensus of solutions with j an inlier (the bound of
  /// the state with j fixed Zero); fixed outliers get -1.  Past `deadline` the remaining free
  /// matches get the trivial bound n (O(n^3) in the worst case: ~0.2 s at n = 637).
  std::vector<int> BoundWithEach(const std::vector<bnb::Fix>& state,
                                 std::chrono::steady_clock::time_point deadline =
                                     std::chrono::steady_clock::time_point::max()) const;

 private:
  int n_ = 0;
  std::vector<std::vector<std::uint8_t>> adj_;
  std::vector<int> degree_order_;  // by decreasing degree: greedy clique growth order
  std::int64_t edges_ = 0;
};

/// The interval [lo, hi] of the angle X_i C X_j for C in the ball (see the header comment).
void SubtendedAngleRange(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                         const CameraCenterBall& ball, double* lo, double* hi);

}  // namespace certigeo::absolute_pose
