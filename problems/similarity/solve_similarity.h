// certigeo::similarity — the whole job: incumbent search, certified branch and bound, and the
// final refinement on the certified inlier set.
#pragma once

#include <string>
#include <vector>

#include "bnb/options.h"
#include "bnb/report.h"
#include "problems/similarity/similarity_data.h"
#include "problems/similarity/similarity_module.h"

namespace certigeo::similarity {

struct SolveOptions {
  ModuleOptions module;
  double time_limit_s = 0.0;   ///< 0 = none
  int num_threads = 0;         ///< 0 = all cores
  std::int64_t max_nodes = 0;  ///< 0 = none
  std::uint64_t seed = 0;      ///< RANSAC / guided search seed
  bool refine = true;          ///< LMI-constrained least squares on the inliers, then projection
};

struct SolveResult {
  std::string status;              ///< "optimal" only when the gap is closed and re-verified
  bnb::Status bnb_status = bnb::Status::InvalidInput;
  std::vector<int> inliers;        ///< 0-based, ascending; all within epsilon of `model`
  int num_inliers = 0;
  int upper_bound = 0;             ///< proven maximum consensus
  SimilarityModel model;           ///< final transform (refined when that keeps every inlier)
  SimilarityModel certified_model; ///< the incumbent's transform, before refinement
  std::vector<double> residuals;   ///< per point, of `model`
  std::int64_t nodes = 0;
  std::int64_t sdp_solves = 0, sdp_failures = 0;
  int preprocess_fixings = 0;
  int ransac_inliers = 0;          ///< consensus of the initial incumbent
  double time_s = 0.0;
  std::string message;
};

/// Solves `data` (validated first: invalid data gives status "invalid_input" and a message).
SolveResult SolveSimilarity(const SimilarityData& data, const SolveOptions& options);

/// LMI-constrained least squares (paper Result 4.2): min sum_i ||S u_i + t - v_i||^2 over the
/// given indices s.t. alpha I4 + L(S) >= 0, scale range; then projected to a true similarity.
/// The relaxed optimum is a lower bound on the least-squares cost of every true similarity
/// (*relaxed_cost, if given); its projection is compared with the closed-form Umeyama fit (the
/// exact least-squares similarity up to the scale clamp) and the cheaper one is returned.
bool RefineOnInliers(const SimilarityData& data, const std::vector<int>& inliers,
                     SimilarityModel* out, double* relaxed_cost = nullptr);

}  // namespace certigeo::similarity
