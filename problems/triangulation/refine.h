// certigeo::triangulation (internal) — local refinement of the reprojection error and the
// inlier-set fixed point used by every recovery path.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation::internal {

/// Minimizes sum over `views` of the squared reprojection error (px^2) from X0 with NLopt
/// (SLSQP, analytic gradient; NLopt 2.7 L-BFGS stops with a generic failure on these).  Returns the better of X0 and the result.
Eigen::Vector3d RefineOnViews(const TriangulationProblem& problem, const std::vector<int>& views,
                              const Eigen::Vector3d& X0);

/// Refines on the inliers of X0 (or all views when `robust` is false), re-evaluates the inlier
/// set and repeats while the objective improves (at most a few rounds).  Returns the point with
/// the lowest objective: TLS cost (robust) or the plain sum of squared errors.
Eigen::Vector3d PolishCandidate(const TriangulationProblem& problem, bool robust,
                                const Eigen::Vector3d& X0, const std::vector<int>& hint_inliers);

/// TLS cost (robust) or sum of squared errors over all views (non-robust), px^2.
double Objective(const TriangulationProblem& problem, bool robust, const Eigen::Vector3d& X,
                 std::vector<int>* inliers);

}  // namespace certigeo::triangulation::internal
