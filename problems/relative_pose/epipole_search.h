// Certified maximum consensus over (R, t) by branch and bound over the two epipoles.
//
// Parametrization.  E = [t]x R has the epipoles e2 = t (view 2) and e1 = R' t (view 1).  Fix
// frames (g1, h1, e1) and (g2, h2, e2); every R with R e1 = e2 is R_e2(theta) * Rbase, where
// Rbase maps frame 1 onto frame 2 and R_e2(theta) turns about e2.  With polar angles a_k and
// dihedral angles p_k of the bearings around their epipole (f_k = cos a_k e_k + sin a_k
// (cos p_k g_k + sin p_k h_k)) the criterion's residual is exactly
//   f2' E f1 = sin a1 sin a2 sin(p2 - p1 - theta),
// so for fixed epipoles each match is an arc of theta (mod pi) and the best theta is a 1-D
// interval stabbing, O(N log N).  The search splits the epipole pairs (4-D; the arcs hold the
// remaining degree of freedom exactly).
//
// Bound of a cell (e1 within b1 of its centre c1, e2 within b2 of c2).  Write e_k = Q_k c_k
// with Q_k the shortest rotation (axis perpendicular to c_k, angle <= b_k): the residual at
// (e1, e2, R) equals the residual at the centres of the bearings Q1' f1 and Q2' f2, for a
// rotation mapping c1 to c2.  Turning f about an axis perpendicular to c by at most b moves its
// dihedral angle around c by at most asin((1 - cos b) + |cot a| sin b) and its polar angle by at
// most b.  So match i can be an inlier somewhere in the cell only if theta is within
//   d1_i + d2_i + asin(eps / (min sin a1' * min sin a2'))
// of p2_i - p1_i (mod pi), and the deepest point of those widened arcs bounds the cell.  The
// |cot a| factor is what makes this bound sharp: for image points far from the epipole (a near
// 90 degrees, sideways motion) a displaced epipole mostly turns every dihedral angle by the same
// amount, which theta absorbs.  For a square cell the shift is sharpened further by the
// square's extent across the plane (c, f) instead of the cap radius (SquareShift in the .cc).
//
// Domain.  (e1, e2) and (-e1, -e2) give +-E (the same consensus), so e1 ranges over the cube-map
// faces +x, +y, +z (one of each antipodal pair) and e2 over all six faces; the twisted pair
// (theta + pi) is the same arc mod pi.  Cells are squares of the gnomonic cube map, whose
// spherical image lies in the cap of the largest corner angle around the centre direction.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/search_result.h"

namespace certigeo::relative_pose {

struct EpipoleSearchOptions {
  std::int64_t max_nodes = 0;  ///< 0 = none
  double time_limit_s = 0.0;   ///< 0 = none
  double min_radius = 1e-9;    ///< cells whose caps are below this radius are left open
  int num_threads = 1;         ///< cells are bounded in parallel batches; result independent
};

using EpipoleSearchResult = SearchResult;

/// Upper bound on the consensus of every (R, t) whose epipoles lie within b1 of c1 (view 1) and
/// within b2 of c2 (view 2); c1, c2 unit, 0 <= b < pi / 2.  Exposed for tests of bound validity.
int EpipoleCapBound(const RelativePoseData& data, const Eigen::Vector3d& c1, double b1,
                    const Eigen::Vector3d& c2, double b2);

/// A square [u - half, u + half] x [v - half, v + half] of one face of the gnomonic cube map:
/// face = 2 * axis + (1 if the face is at -1 on that axis), and the point (u, v) of the face is
/// the unit vector along p with p[axis] = +-1, p[(axis + 1) % 3] = u, p[(axis + 2) % 3] = v.
/// The search's cells are pairs of these (one per view).
struct CubeMapSquare {
  int face = 0;
  double u = 0.0, v = 0.0, half = 1.0;
};
Eigen::Vector3d CubeMapPoint(int face, double u, double v);

/// Upper bound on the consensus of every (R, t) with e1 in square s1 and e2 in square s2: the
/// bound the search uses for a cell.  Exposed for tests of bound validity.
int EpipoleCellBound(const RelativePoseData& data, const CubeMapSquare& s1,
                     const CubeMapSquare& s2);

/// The best rotation for fixed epipoles (exact 1-D stabbing): a true essential matrix with
/// epipoles e1, e2 and its consensus under the InlierSet formula.
RelativePoseModel BestRotationForEpipoles(const RelativePoseData& data, const Eigen::Vector3d& e1,
                                          const Eigen::Vector3d& e2, int* count);

/// Maximizes the consensus starting from `incumbent` (E rebuilt as [t]x R; its InlierSet count
/// is the initial lower bound; pass the RANSAC model).
EpipoleSearchResult SearchEpipoles(const RelativePoseData& data,
                                   const RelativePoseModel& incumbent,
                                   const EpipoleSearchOptions& options);

namespace internal {
/// atan2 by a polynomial (Abramowitz & Stegun 4.4.49) within kFastAtanError radians; the cell
/// bounds pad every arc by that error.  Exposed for the test of the error bound.
inline constexpr double kFastAtanError = 2e-8;
double FastAtan2(double y, double x);
/// An upper bound on asin(x), 0 <= x < 1 (exact std::asin from 1/2 on).
double AsinUpper(double x);
}  // namespace internal

}  // namespace certigeo::relative_pose
