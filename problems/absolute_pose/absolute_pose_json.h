// certigeo::absolute_pose — the JSON problem file and result (a contract of `certigeo solve`).
//
// Problem: {"kind": "absolute_pose", "points": [[X,Y,Z],...], "pixels": [[u,v],...],
//           "K": [[fx,s,cx],[0,fy,cy],[0,0,1]], "epsilon": 2.0}
//   optional: "prior_R": 3x3, "max_rotation_deg": 30, "camera_center_box": [[x,y,z],[x,y,z]]
// Result:  {"status", "num_inliers", "inliers", "upper_bound", "num_points", "nodes", "time_s",
//           "model": {"R" (3x3 nested rows), "t"}, "errors_px", "epsilon", "ransac_inliers",
//           "sdp_solves", "sdp_failures", "domain": {"center", "radius", ...}, "message"}
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {

/// Parses a problem object (and validates it); false with a message naming the offending field
/// (and index) otherwise.
bool ParseAbsolutePoseJson(const nlohmann::json& j, AbsolutePoseData* data, std::string* why);

/// The problem object for `data` (inverse of ParseAbsolutePoseJson).
nlohmann::json ProblemToJson(const AbsolutePoseData& data);

/// The result object printed by `certigeo solve`.
nlohmann::json ResultToJson(const AbsolutePoseData& data, const SolveResult& result);

}  // namespace certigeo::absolute_pose
