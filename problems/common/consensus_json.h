// The result fields every consensus-maximization kind prints (`certigeo solve` contract):
// kind, status, num_inliers, inliers, upper_bound, num_points, nodes, time_s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace certigeo::problems {

inline nlohmann::json ConsensusResultJson(const std::string& kind, const std::string& status,
                                          int num_inliers, const std::vector<int>& inliers,
                                          int upper_bound,
                                          int num_points, std::int64_t nodes, double time_s) {
  nlohmann::json j;
  j["kind"] = kind;
  j["status"] = status;
  j["num_inliers"] = num_inliers;
  j["inliers"] = inliers;
  j["upper_bound"] = upper_bound;
  j["num_points"] = num_points;
  j["nodes"] = nodes;
  j["time_s"] = time_s;
  return j;
}

}  // namespace certigeo::problems
