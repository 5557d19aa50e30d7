// certigeo::similarity — does one similarity make every point of a set an inlier?
//
// Deciding it exactly is nonconvex (the rotation).  Two one-sided answers close most cases:
//   - MinimaxFit: a local minimizer of max_i ||s R u_i + t - v_i|| (NLopt, from the Umeyama
//     fit); a value <= epsilon is a constructive "yes";
//   - MinimaxLowerBound: the same minimax over the scaled-orbitope relaxation, solved as an SDP;
//     its safe lower bound > epsilon is a proof of "no".
#pragma once

#include <vector>

#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity {

/// Locally minimizes the largest residual over `idx`, starting from *model (updated in place).
/// Returns the largest residual reached.
double MinimaxFit(const SimilarityData& data, const std::vector<int>& idx, SimilarityModel* model);

/// A valid lower bound on min over true similarities (scale in range) of max_{i in idx} residual;
/// -infinity when the SDP gives no certificate.
double MinimaxLowerBound(const SimilarityData& data, const std::vector<int>& idx, bool use_lmi);

}  // namespace certigeo::similarity
