// certigeo::relative_pose — the JSON problem file and result (a contract of `certigeo solve`).
//
// Problem: {"kind": "relative_pose", "pixels1": [[u,v],...], "pixels2": [[u,v],...],
//           "K1": [[fx,s,cx],[0,fy,cy],[0,0,1]], "K2": ..., "epsilon": 0.004}
// Result:  {"status", "num_inliers", "inliers", "upper_bound", "num_points", "nodes", "time_s",
//           "model": {"R", "t", "E"} (3x3 row-major nested), "algebraic_errors",
//           "sampson_errors_px", "epsilon", "ransac_inliers", "sdp_solves", "sdp_failures",
//           "message"}
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

/// Parses and validates a problem object; false with a message naming the offending field
/// (or the validation failure, e.g. a degenerate configuration) otherwise.
bool ParseRelativePoseJson(const nlohmann::json& j, RelativePoseData* data, std::string* why);

/// The problem object of `data` (the inverse of ParseRelativePoseJson).
nlohmann::json ProblemToJson(const RelativePoseData& data);

/// The result object printed by `certigeo solve`.
nlohmann::json ResultToJson(const RelativePoseData& data, const SolveResult& result);

}  // namespace certigeo::relative_pose
