// certigeo::sdp — builders for the two forms problem modules write, mapped onto ConicProblem.
//
//   Standard form:  minimize <C, X>  s.t.  <A_k, X> = b_k (k = 1..m),  X in K
//   LMI form:       minimize c'y     s.t.  F0 + sum_i y_i F_i in K
//
// Both keep the caller's sign of the objective: StandardFormValue() turns the ConicProblem's
// optimum back into the standard form's optimum, and the LMI form needs no conversion.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::sdp {

/// min <C,X> s.t. <A_k,X> = b_k, X in K  ->  ConicProblem (D) with A0 = -C, c = b.
/// The ConicProblem's optimal value is -(standard-form optimum); X is the same matrix, and -y
/// are the standard form's multipliers (C - sum_k (-y_k) A_k = Z in K).
ConicProblem FromStandardForm(const std::vector<Cone>& cones, const SparseBlockMatrix& C,
                              const std::vector<SparseBlockMatrix>& A, const Eigen::VectorXd& b);

/// Optimal value of the standard form from the ConicProblem's objective value.
inline double StandardFormValue(double conic_value) { return -conic_value; }

/// min c'y s.t. F0 + sum_i y_i F_i in K  ->  ConicProblem (P) with A0 = -F0, A_i = F_i.
ConicProblem FromLmiForm(const std::vector<Cone>& cones, const Eigen::VectorXd& c,
                         const SparseBlockMatrix& F0, const std::vector<SparseBlockMatrix>& F);

}  // namespace certigeo::sdp
