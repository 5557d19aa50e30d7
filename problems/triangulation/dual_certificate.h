// certigeo::triangulation (internal) — safe bounds from Lagrange multipliers and the KKT solve
// for the multipliers of a rank-one candidate (the dual-certificate fast path).
//
// The conic problem is the standard form of qcqp.h through sdp::FromStandardForm: block 0 is
// W (PSD), block 1 the inequality slacks; its (P) slack is Z(y) = C + sum y_i A_i.  For ANY y
// whose inequality multipliers satisfy y_j <= 0, and any feasible W with <C,W> <= U,
//     <C, W> = <Z(y), X> - c'y  >=  -c'y + min(0, lambda_min(Z_0(y))) * tr(W),
// and tr(W) <= trace_bound(U) (relaxations.h argues it per relaxation), so
//     bound = -c'y + min(0, lambda_min - margin) * trace_bound
// is a valid lower bound on the relaxation optimum, whatever produced y.  `margin` covers the
// eigenvalue round-off.  A rank-one candidate w with Z_0(y) w = 0 and Z_0(y) >= 0 makes the
// bound equal to w'Cw: the candidate is optimal for the relaxation.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::triangulation::internal {

struct MultiplierBound {
  bool valid = false;
  double bound = 0.0;         ///< relaxation objective units
  double min_eig = 0.0;       ///< lambda_min of Z_0(y)
  double kkt_residual = 0.0;  ///< |Z_0(y) w| / (1 + |C w|)
  Eigen::VectorXd y;
};

/// The bound above for given multipliers (inequality multipliers > 0 are clamped to 0).
MultiplierBound BoundFromMultipliers(const sdp::ConicProblem& p, const Eigen::VectorXd& y,
                                     double trace_bound, const Eigen::VectorXd* w);

/// Multipliers for the candidate w from the stationarity condition Z_0(y) w = 0, with inactive
/// inequality multipliers fixed at 0.  Its solutions form an affine set.  With
/// `max_projection_iters` = 0: the least-norm correction of y0 (zero when null).  Otherwise the
/// solution closest to y0 in the matrix metric, then up to that many alternating projections
/// (PSD matrices with w in the kernel <-> the affine set, Frobenius metric through the sparse
/// Gram matrix of the constraints) looking for a PSD slack, stopping once the bound reaches
/// `target_bound`.  Returns the best valid bound found; its validity never depends on the
/// search (BoundFromMultipliers re-derives it from y and the data).
MultiplierBound CertifyCandidate(const sdp::ConicProblem& p, const Eigen::VectorXd& w,
                                 const Eigen::VectorXd* y0, double trace_bound,
                                 int max_projection_iters = 0,
                                 double target_bound = std::numeric_limits<double>::infinity());

}  // namespace certigeo::triangulation::internal
