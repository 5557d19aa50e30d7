// certigeo::absolute_pose — the exact decision at a leaf: can one pose (camera centre in the
// domain) make every match of `idx` an inlier?
//
// "Yes" needs a witness: a pose found by local fits (hints, P3P on subsets, Levenberg-Marquardt,
// minimax) that InlierSet confirms.  "No" needs a proof: first the camera-centre search of
// pose_space_bound.h with every match required (budget 50 boxes per cube), then, if that is
// undecided, a branch and bound over rotation
// vectors in [-pi, pi]^3.  For a cube with centre R_c and half side h every rotation is within
// sqrt(3) h of R_c, and an inlier's ray R (X_i - C) is within tol_i of the bearing f_i, so
// X_i - C lies in the circular cone of half-angle tol_i + sqrt(3) h around R_c' f_i: an SOCP in
// C (with the ball) whose infeasibility, shown by a positive safe lower bound on its slack,
// removes the cube.  At small cubes the centre rotation is tried with the exact pixel cones.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {

enum class Decision { Feasible, Infeasible, Undecided };

struct LeafStats {
  std::int64_t socp_solves = 0;
  std::int64_t cubes = 0;
};

/// Local search for a witness pose only (no proof of "no").
bool FindWitness(const AbsolutePoseData& data, const PoseGeometry& geo, const std::vector<int>& idx,
                 const std::vector<PoseModel>& hints, PoseModel* witness);

/// FindWitness, then the rotation search with at most max_cubes cubes (Undecided past that
/// or past `deadline`).
Decision DecideInliers(const AbsolutePoseData& data, const PoseGeometry& geo,
                       const std::vector<int>& idx, const std::vector<PoseModel>& hints,
                       int max_cubes, PoseModel* witness, LeafStats* stats = nullptr,
                       std::chrono::steady_clock::time_point deadline =
                           std::chrono::steady_clock::time_point::max());

}  // namespace certigeo::absolute_pose
