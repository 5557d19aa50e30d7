// `certigeo solve` for {"kind": "relative_pose", ...} (problems/relative_pose).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/relative_pose/relative_pose_json.h"
#include "tools/commands.h"

namespace certigeo::cli {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << "\n"
            << "inliers       " << j["num_inliers"] << " of " << j["num_points"]
            << " (proven maximum " << j["upper_bound"] << ")\n"
            << "model         t " << j["model"]["t"] << "\n"
            << "              R " << j["model"]["R"] << "\n"
            << "search        " << j["nodes"] << " rotation cubes, RANSAC " << j["ransac_inliers"]
            << " inliers, " << j["time_s"] << " s\n";
  if (!j["message"].get<std::string>().empty()) {
    std::cout << "message       " << j["message"].get<std::string>() << "\n";
  }
}

int SolveRelativePoseFile(const nlohmann::json& problem, const SolveArgs& args) {
  relative_pose::RelativePoseData data;
  std::string why;
  if (!relative_pose::ParseRelativePoseJson(problem, &data, &why)) {
    std::cerr << "certigeo solve: " << args.file << ": " << why << "\n";
    return kExitBadInput;
  }
  // The certificate comes from the rotation-space search (docs/relative_pose.md); the SDP
  // big-M relaxation options of the other consensus kinds have no counterpart yet.
  if (args.no_lmi || args.formulation != "per_point" || !args.export_sdpa.empty()) {
    std::cerr << "certigeo solve: relative_pose does not support --no-lmi, --formulation or "
                 "--export-sdpa (its bound is the rotation-space search, not an SDP)\n";
    return kExitBadInput;
  }
  relative_pose::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  options.num_threads = args.threads;
  options.seed = args.seed;
  const relative_pose::SolveResult result = relative_pose::SolveRelativePose(data, options);
  const nlohmann::json out = relative_pose::ResultToJson(data, result);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintHuman(out);
  }
  if (result.status == "invalid_input") return kExitBadInput;
  return result.status == "optimal" ? kExitCertified : kExitUncertified;
}

const bool kRegistered = RegisterSolveKind("relative_pose", &SolveRelativePoseFile);

}  // namespace

}  // namespace certigeo::cli
