// certigeo::similarity — exact decision for a fixed inlier set by branch and bound over SO(3).
//
// Question: is there a similarity (scale in range) with every point of `idx` within epsilon?
// For rotations in an angle-axis cube of half-width d around R0, |R u - R0 u| <= |u| b with
// b = 2 sin(min(pi, sqrt(3) d) / 2) (Hartley & Kahl), so
//   exists (s, t): |s R0 u_i + t - v_i| <= eps + s b |u_i|  for all i
// is necessary for the cube to hold a solution (an SOCP in (s, t)).  Cubes failing it are
// discarded; a cube centre whose exact SOCP (b = 0) reaches eps is a witness.  The search is
// complete up to its cube budget; past it the answer is Undecided, never a guess.
#pragma once

#include <chrono>
#include <vector>

#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity {

enum class Decision { Feasible, Infeasible, Undecided };

struct RotationSearchOptions {
  int max_cubes = 3000;
  /// Past this instant the search stops with Undecided (each cube is an SOCP: a budget of 3000
  /// is ~0.3 s in Release but many seconds under sanitizers or load, so the cap alone cannot
  /// keep a time limit).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// Decides the question above; on Feasible, *witness has every point of idx within epsilon
/// (checked directly on the residuals).
Decision DecideCommonInliers(const SimilarityData& data, const std::vector<int>& idx,
                             const RotationSearchOptions& options, SimilarityModel* witness);

}  // namespace certigeo::similarity
