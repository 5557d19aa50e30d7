// certigeo::sdp — certificate computation and checking, independent of the solver internals.
//
// Everything here is recomputed from the problem data and the returned (y, X, Z): nothing the
// iteration loop computed is trusted.  The branch and bound prunes on safe_lower_bound only.
#pragma once

#include <string>
#include <vector>

#include "sdp/problem.h"
#include "sdp/settings.h"
#include "sdp/solution.h"

namespace certigeo::sdp {

/// Fills a Certificate from (problem, y, X).  Z is recomputed as sum y_i A_i - A0.
/// `y_bound` is Settings::y_bound (0 = unknown).
///
/// The safe bounds are proven against rounding: Z(y) must clear the eigensolver's and its own
/// formation error (16 n eps |Z|_F + gamma(t) | |A0| + sum |y_i| |A_i| |_F per PSD block) for
/// c'y to count as an upper bound.  At a rank-deficient optimum the returned y sits on the
/// boundary within that error, so `upper_candidates` (optional, tried in order) may list
/// other points, typically the solver's last iterates, which are further inside: the first
/// that clears the test gives the upper bound and is stored as Certificate::upper_bound_y.
/// `lower_candidate` (optional) is one more point, typically the lowest-objective iterate with
/// Z(y) near K that the solver saw (a stalled solve ends at a worse point than one it passed).
/// It is tried when its c'y is below the bound proven so far; when it fails the test and a
/// witness exists, the blends (1 - w) candidate + w witness, w = 0.01, 0.03, 0.1, 0.3, are
/// tried in turn, and the first that clears the test replaces the bound
/// (Certificate::upper_bound_blend = w).  Every candidate is checked from the data alone, like y.
Certificate ComputeCertificate(const ConicProblem& problem, const Eigen::VectorXd& y,
                               const BlockMatrix& X, double y_bound,
                               const std::vector<Eigen::VectorXd>* upper_candidates = nullptr,
                               const Eigen::VectorXd* lower_candidate = nullptr);

/// Residual of the infeasibility ray in `solution` (recomputed from the data):
///   PrimalInfeasible: ||A(X)||_2 / <A0, X>, +inf unless X is in K and <A0, X> > 0;
///   DualInfeasible:   dist(sum y_i A_i, K) / (-c'y), +inf unless c'y < 0.
/// Other statuses: +inf.
double RayResidual(const ConicProblem& problem, const Solution& solution);

/// Whether the primal ray X (status PrimalInfeasible) proves that no y with |y|_inf <= y_bound
/// makes Z(y) = sum y_i A_i - A0 lie in K, with every rounding charged (see
/// Certificate::infeasibility_proven).  False when y_bound <= 0.
bool ProvesPrimalInfeasibleInBox(const ConicProblem& problem, const BlockMatrix& X,
                                 double y_bound);

/// Whether a caller may discard `solution`'s problem as infeasible (status PrimalInfeasible):
/// with settings.y_bound > 0, only when Certificate::infeasibility_proven (a proof within the
/// box); without a box, when the ray passes the residual test (RayResidual finite), the same
/// standard as that case's safe lower bound.
bool MayDiscardAsInfeasible(const Solution& solution, const Settings& settings);

/// Re-derives the certificate of `solution` and checks that its status is justified:
/// Solved/AlmostSolved need gap and residuals within the matching tier of `settings` (which
/// bound Z's distance to its cone), X in its cone up to the eigensolver's round-off
/// (16 n eps ||X_k||_F per block), and safe_lower_bound <= primal_obj + slack; infeasibility
/// statuses need a valid normalized ray.  Returns false and explains in *why otherwise.
bool VerifyCertificate(const ConicProblem& problem, const Solution& solution,
                       const Settings& settings, std::string* why);

}  // namespace certigeo::sdp
