// certigeo::sdp (internal) — presolve: linearly dependent equality constraints.
//
// When some A_k is a combination of the others, the Schur matrix is singular at every iterate
// and y drifts along the null space of A' until round-off in A'y ruins Z.  If the combination is
// consistent (c_k equals the same combination of the c's), y_k can be fixed at zero without
// changing the optimum: sum y_i A_i is unchanged when y_k's share moves to the others, and so is
// c'y.  If it is not consistent, (D) is infeasible and the problem is left to the solver, which
// finds the ray.
#pragma once

#include <vector>

#include "sdp/problem.h"

namespace certigeo::sdp::internal {

/// Problems up to this many variables are checked (a dense pivoted Cholesky of the m x m Gram
/// matrix of the A_i); larger ones only when m exceeds the dimension of the cone product, where
/// dependence is certain.
constexpr int kPresolveMaxVars = 200;
/// ... and never beyond this many (the dense Gram matrix and its factorization are O(m^2), O(m^3)).
constexpr int kPresolveMaxDependentVars = 3000;

/// Finds a maximal independent subset of the A_i (in their original order) when the dependent
/// ones are consistent; returns false when nothing is to be removed (independent, inconsistent,
/// or too large to check).
bool FindIndependentConstraints(const ConicProblem& problem, std::vector<int>* keep);

/// The problem restricted to the variables in `keep` (cones and A0 unchanged).
ConicProblem RestrictVariables(const ConicProblem& problem, const std::vector<int>& keep);

}  // namespace certigeo::sdp::internal
