// `certigeo solve` for {"kind": "triangulation", ...} (problems/triangulation).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/triangulation/triangulation.h"
#include "problems/triangulation/triangulation_json.h"
#include "sdp/sdpa_io.h"
#include "tools/commands.h"

namespace certigeo::cli {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << " (relaxation "
            << j["relaxation_used"].get<std::string>() << ")\n"
            << "point         " << j["point"] << "\n"
            << "inliers       " << j["inliers"] << "\n"
            << "cost          " << j["cost"] << " px^2, lower bound " << j["lower_bound"]
            << ", gap " << j["gap"] << "\n"
            << "eigenvalues   " << j["eigenvalues"] << "\n"
            << "time          " << j["time_s"] << " s" << "\n"
            << "message       " << j["message"].get<std::string>() << "\n";
}

int SolveTriangulationFile(const nlohmann::json& problem, const SolveArgs& args) {
  triangulation::TriangulationProblem p;
  std::string why;
  if (!triangulation::ParseTriangulationJson(problem, &p, &why)) {
    std::cerr << "certigeo solve: " << args.file << ": " << why << "\n";
    return kExitBadInput;
  }
  double scale = 0.0;  // px^2 per unit of the exported SDP's objective
  if (!args.export_sdpa.empty()) {
    // The relaxation Triangulate() starts with (auto: RT), in its scaled units.
    const triangulation::Relaxation r = p.relaxation == triangulation::Relaxation::Auto
                                            ? triangulation::Relaxation::RT
                                            : p.relaxation;
    const sdp::ConicProblem sdp = triangulation::BuildRelaxationSdp(p, r, &scale);
    if (!sdp::WriteSdpa(sdp, args.export_sdpa, &why)) {
      std::cerr << "certigeo solve: cannot write " << args.export_sdpa << ": " << why << "\n";
      return kExitBadInput;
    }
  }
  triangulation::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  const triangulation::TriangulationResult result = triangulation::Triangulate(p, options);
  nlohmann::json out = triangulation::ResultToJson(result);
  if (scale > 0) out["sdp_objective_scale"] = scale;
  if (result.status == "invalid_input") {
    std::cerr << "certigeo solve: " << args.file << ": " << result.message << "\n";
    if (args.json) std::cout << out.dump(2) << "\n";
    return kExitBadInput;
  }
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintHuman(out);
  }
  return result.certified ? kExitCertified : kExitUncertified;
}

const bool kRegistered = RegisterSolveKind("triangulation", &SolveTriangulationFile);

}  // namespace

}  // namespace certigeo::cli
