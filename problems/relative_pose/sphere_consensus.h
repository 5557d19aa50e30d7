// Maximum consensus of "bands" on the unit sphere: the translation subproblem of relative pose.
//
// For a fixed rotation R, match i is an inlier of (R, t) iff |t . n_i| <= c_i with
// n_i = R f1_i x f2_i (since f2' [t]x R f1 = t . (R f1 x f2)).  Each match is therefore a
// closed band around a great circle, and the best t is the deepest point of the arrangement.
// The depth is maximal on some band boundary (a small circle), so sweeping every boundary
// circle against all other bands gives the exact maximum in O(N^2 log N).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace certigeo::relative_pose {

struct SphereConsensus {
  int count = 0;                         ///< max number of bands containing one point
  bool exact = true;                     ///< false: stopped early once count > stop_above
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();  ///< a unit point of that depth
};

/// Max over unit t of #{i : |t . n_i| <= c_i} (n_i need not be unit; c_i >= 0).  `slack`
/// widens every band (an absolute angle margin), so the count never understates the exact
/// maximum because of rounding.  With slack = 0 (witness mode) `count` is the depth `t`
/// actually attains, evaluated directly (it can fall short of the exact maximum only through
/// rounding at band boundaries).
/// With stop_above >= 0 the sweep stops as soon as a point deeper than stop_above is found
/// (then `exact` is false and `count` is only a lower estimate of the maximum), and boundary
/// circles that cannot beat stop_above are skipped; use it when only "is the maximum above
/// stop_above?" matters.
SphereConsensus MaxBandConsensus(const std::vector<Eigen::Vector3d>& n,
                                 const std::vector<double>& c, double slack, int stop_above = -1);

}  // namespace certigeo::relative_pose
