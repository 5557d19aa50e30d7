// The `certigeo solve` summary of {"kind": "relative_pose", ...} (problems/relative_pose).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/registry.h"

namespace certigeo::cli::solve_relative_pose_kind {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << "\n"
            << "inliers       " << j["num_inliers"] << " of " << j["num_points"]
            << " (proven maximum " << j["upper_bound"] << ")\n"
            << "model         t " << j["model"]["t"] << "\n"
            << "              R " << j["model"]["R"] << "\n"
            << "search        " << j["nodes"] << " search cells, RANSAC " << j["ransac_inliers"]
            << " inliers, " << j["time_s"] << " s\n";
  if (!j["message"].get<std::string>().empty()) {
    std::cout << "message       " << j["message"].get<std::string>() << "\n";
  }
}

const bool kRegisteredSolveRelativePoseKind = RegisterSolveKind("relative_pose", &PrintHuman);

}  // namespace

}  // namespace certigeo::cli::solve_relative_pose_kind
