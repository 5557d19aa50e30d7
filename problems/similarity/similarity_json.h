// certigeo::similarity — the JSON problem file and result (a contract of `certigeo solve`).
//
// Problem: {"kind": "similarity", "source": [[x,y,z],...], "target": [[x,y,z],...],
//           "epsilon": 0.05, "scale_range": [0.2, 5.0]}   (scale_range optional)
// Result:  {"status", "num_inliers", "inliers", "upper_bound", "nodes", "time_s",
//           "model": {"scale", "R" (3x3 row-major nested), "t"}, ...}
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "problems/similarity/similarity_data.h"
#include "problems/similarity/solve_similarity.h"

namespace certigeo::similarity {

/// Parses a problem object; false with a message naming the offending field otherwise.
bool ParseSimilarityJson(const nlohmann::json& j, SimilarityData* data, std::string* why);

/// The result object printed by `certigeo solve`.
nlohmann::json ResultToJson(const SimilarityData& data, const SolveResult& result);

}  // namespace certigeo::similarity
