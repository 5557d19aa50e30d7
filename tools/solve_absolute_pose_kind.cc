// The `certigeo solve` summary of {"kind": "absolute_pose", ...} (problems/absolute_pose).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/registry.h"

namespace certigeo::cli::solve_absolute_pose_kind {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << "\n"
            << "inliers       " << j["num_inliers"] << " of " << j["num_points"]
            << " (proven maximum " << j["upper_bound"] << ")\n"
            << "model         t " << j["model"]["t"] << "\n"
            << "              R " << j["model"]["R"] << "\n"
            << "domain        camera centre within " << j["domain"]["radius"] << " of "
            << j["domain"]["center"] << "\n"
            << "search        " << j["nodes"] << " nodes, " << j["sdp_solves"] << " SDP solves, "
            << j["pose_space_boxes"] << " pose boxes, " << j["time_s"] << " s\n";
  const std::string msg = j["message"].get<std::string>();
  if (!msg.empty()) std::cout << "message       " << msg << "\n";
}

const bool kRegisteredSolveAbsolutePoseKind = RegisterSolveKind("absolute_pose", &PrintHuman);

}  // namespace

}  // namespace certigeo::cli::solve_absolute_pose_kind
