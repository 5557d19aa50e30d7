// `certigeo solve` for {"kind": "absolute_pose", ...} (problems/absolute_pose).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/absolute_pose_json.h"
#include "problems/absolute_pose/solve_internal.h"
#include "sdp/sdpa_io.h"
#include "tools/commands.h"

namespace certigeo::cli {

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

int SolveAbsolutePoseFile(const nlohmann::json& problem, const SolveArgs& args) {
  absolute_pose::AbsolutePoseData data;
  std::string why;
  if (!absolute_pose::ParseAbsolutePoseJson(problem, &data, &why)) {
    std::cerr << "certigeo solve: " << args.file << ": " << why << "\n";
    return kExitBadInput;
  }
  absolute_pose::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  options.num_threads = args.threads;
  options.seed = args.seed;
  options.use_lmi = !args.no_lmi;
  if (args.formulation == "faithful") {
    options.faithful = true;
  } else if (args.formulation != "per_point") {
    std::cerr << "certigeo solve: --formulation must be per_point or faithful\n";
    return kExitBadInput;
  }
  const absolute_pose::SolveResult result = absolute_pose::SolveAbsolutePose(data, options);
  if (result.status == "invalid_input") {
    std::cerr << "certigeo solve: " << args.file << ": " << result.message << "\n";
    return kExitBadInput;
  }
  if (!args.export_sdpa.empty()) {
    // The root relaxation over the domain the solve used.
    const absolute_pose::PoseModule module(data, result.domain,
                                           absolute_pose::ToModuleOptions(options));
    if (!sdp::WriteSdpa(module.RootRelaxation(), args.export_sdpa, &why)) {
      std::cerr << "certigeo solve: cannot write " << args.export_sdpa << ": " << why << "\n";
      return kExitBadInput;
    }
  }
  const nlohmann::json out = absolute_pose::ResultToJson(data, result);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintHuman(out);
  }
  return result.status == "optimal" ? kExitCertified : kExitUncertified;
}

const bool kRegistered = RegisterSolveKind("absolute_pose", &SolveAbsolutePoseFile);

}  // namespace

}  // namespace certigeo::cli
