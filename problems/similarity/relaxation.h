// certigeo::similarity — the SDP relaxation of a branch-and-bound node (LMI form).
//
// Variables y = (S row-major (9), t (3), alpha (1), z_f for the free points).  Minimize
// sum z_f subject to
//   alpha I4 + L(S) >= 0             scaled-rotation LMI (Prop. 5.5), unless use_lmi is false
//   scale_min <= alpha <= scale_max
//   0 <= z_f <= 1
//   PerPointBigM: (eps + M_i z_i, S u_i + t - v_i) in SOC(4)      for free i,
//                 (eps,           S u_i + t - v_i) in SOC(4)      for fixed inliers;
//   Faithful:     [I3, r_i; r_i', eps^2 + M z_i] >= 0 with one global M (the paper's Eq. 8).
// Fixed outliers contribute nothing.  Every true similarity with scale in range that makes the
// node's fixed inliers inliers (and has at least one inlier) is feasible with z_i = 0 for its
// inliers and 1 for the rest, so the optimum is a lower bound on the node's free outliers.
#pragma once

#include <cstdint>
#include <vector>

#include "bnb/node.h"
#include "problems/similarity/similarity_data.h"
#include "problems/common/orbitope_map.h"
#include "sdp/problem.h"

namespace certigeo::similarity {

using problems::AddOrbitopeMap;  // L of the paper's Eq. 13 (problems/common/orbitope_map.h)

struct RelaxationLayout {
  int s_var = 0;                ///< S(r,c) is y[s_var + 3r + c]
  int t_var = 9;
  int alpha_var = 12;
  std::vector<int> z_var;       ///< per point: index of its z, or -1 when fixed
  /// A bound on |y|_inf over the whole feasible set (so on the optimum), for
  /// sdp::Settings::y_bound: it makes the solver's safe lower bound a proof.  0 when none is
  /// known (without the LMI, S is bounded only through the data).
  double y_bound = 0.0;
};

struct RelaxationOptions {
  Formulation formulation = Formulation::PerPointBigM;
  bool use_lmi = true;
};

/// Per-point big-M constants M_i: a bound on ||s R u_i + t - v_i|| - eps for every similarity
/// with scale <= scale_max that has an inlier in `anchors` (all points when empty).
std::vector<double> BigM(const SimilarityData& data, const std::vector<int>& anchors);

/// |t|_inf <= ||S u_i + t - v_i|| + ||S u_i|| + |v_i|_inf for S in scale_max conv SO(3): the
/// bound on t that one residual cone of radius `radius` gives (for RelaxationLayout::y_bound).
double TranslationBound(const SimilarityData& data, int i, double radius);

/// Builds the relaxation of `node` (state: Zero = inlier, One = outlier).
sdp::ConicProblem BuildRelaxation(const SimilarityData& data, const std::vector<bnb::Fix>& state,
                                  const RelaxationOptions& options, RelaxationLayout* layout);

}  // namespace certigeo::similarity
