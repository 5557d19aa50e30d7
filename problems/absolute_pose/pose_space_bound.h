// certigeo::absolute_pose — a consensus bound by branch and bound over camera centres (the
// rotation is eliminated per box by an anchor and a one-dimensional stabbing).
//
// Box: a cube of camera centres C with centre C_c and half side h.  Over it the direction of
// X_i - C stays within sigma_i = asin(sqrt(3) h / |X_i - C_c|) of u_i, the direction at C_c.
// An inlier's ray R (X_i - C) is within tol_i of the bearing f_i, so R u_i is within
// e_i = tol_i + sigma_i of f_i.  Take an anchor a that is an inlier: every such R is
// Q Rot(f_a, phi) R_a, with R_a the minimal rotation taking u_a to f_a and Q a rotation by at
// most e_a.  Then match j can be an inlier only if the angle between Rot(f_a, phi) R_a u_j and
// f_j is at most e_j + e_a: an arc of phi, in closed form from the two polar angles about f_a.
// The largest number of arcs with a common phi, plus the anchor, bounds the consensus of the
// poses with centre in the box that have a as an inlier; the maximum over anchors bounds all
// (with required inliers: the minimum over required anchors, counting only phi inside every
// required arc).  Boxes are explored best-first; the result is valid at any budget: the
// maximum of the best consensus found and the open boxes' bounds.  A rotation prior
// angle(R, R0) <= theta is one more required arc: angle(Rot(f_a, phi) R_a, R0) <= theta + e_a,
// a sinusoid condition in phi.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "bnb/node.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

struct PoseSpaceResult {
  int upper_bound = 0;          ///< on the consensus (over non-outlier matches) of poses with
                                ///< centre in the domain and every required match an inlier;
                                ///< only values > target are meaningful
  bool complete = false;        ///< the search ran out of boxes (not of budget)
  std::optional<PoseModel> best;  ///< best pose found at a box centre (domain, prior respected)
  int best_consensus = 0;       ///< its InlierSet size
  std::int64_t boxes = 0;
};

/// Bound for the node `state` (Zero = inlier required, One = outlier).  Boxes whose bound is
/// <= target are dropped (their solutions are not needed), so upper_bound <= target means
/// "nothing better than target".  At most max_boxes boxes; stops at `deadline`.
PoseSpaceResult PoseSpaceBound(const AbsolutePoseData& data, const PoseGeometry& geo,
                               const std::vector<bnb::Fix>& state, int target,
                               std::int64_t max_boxes,
                               std::chrono::steady_clock::time_point deadline =
                                   std::chrono::steady_clock::time_point::max());

/// The anchor bound of one box (exposed for tests): see the header comment.  `cand` lists the
/// matches considered (required ones first, `num_required` of them).  Returns -1 when the
/// required matches cannot all be inliers, else the bound; *R_best gets the rotation at the
/// best arc's middle (for an incumbent).  `impossible`, if given, gets one flag per candidate:
/// 1 when it cannot be an inlier together with a required anchor anywhere in the box (then
/// also nowhere in a sub-box, so the search drops it from the children).
int AnchorBound(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& cand,
                int num_required, const Eigen::Vector3d& centre, double half,
                Eigen::Matrix3d* R_best, std::vector<std::uint8_t>* impossible = nullptr,
                int prune_at = -1);
// (prune_at: a caller that drops boxes with bound <= prune_at may get any such value back
// early, without the exact stabbing count.)

}  // namespace certigeo::absolute_pose
