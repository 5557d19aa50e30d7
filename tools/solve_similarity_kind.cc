// `certigeo solve` for {"kind": "similarity", ...} (problems/similarity).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"
#include "sdp/sdpa_io.h"
#include "tools/commands.h"

namespace certigeo::cli {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << "\n"
            << "inliers       " << j["num_inliers"] << " of " << j["num_points"]
            << " (proven maximum " << j["upper_bound"] << ")\n"
            << "model         scale " << j["model"]["scale"] << ", t " << j["model"]["t"] << "\n"
            << "              R " << j["model"]["R"] << "\n"
            << "search        " << j["nodes"] << " nodes, " << j["sdp_solves"] << " SDP solves, "
            << j["time_s"] << " s\n";
}

int SolveSimilarityFile(const nlohmann::json& problem, const SolveArgs& args) {
  similarity::SimilarityData data;
  std::string why;
  if (!similarity::ParseSimilarityJson(problem, &data, &why)) {
    std::cerr << "certigeo solve: " << args.file << ": " << why << "\n";
    return kExitBadInput;
  }
  similarity::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  options.num_threads = args.threads;
  options.seed = args.seed;
  options.module.relaxation.use_lmi = !args.no_lmi;
  options.module.use_scale_bounds = !args.no_scale_bounds;
  if (args.formulation == "faithful") {
    options.module.relaxation.formulation = similarity::Formulation::Faithful;
  } else if (args.formulation != "per_point") {
    std::cerr << "certigeo solve: --formulation must be per_point or faithful\n";
    return kExitBadInput;
  }
  if (!args.export_sdpa.empty()) {
    const similarity::SimilarityModule module(data, options.module);
    if (!sdp::WriteSdpa(module.RootRelaxation(), args.export_sdpa, &why)) {
      std::cerr << "certigeo solve: cannot write " << args.export_sdpa << ": " << why << "\n";
      return kExitBadInput;
    }
  }
  const similarity::SolveResult result = similarity::SolveSimilarity(data, options);
  const nlohmann::json out = similarity::ResultToJson(data, result);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintHuman(out);
  }
  return result.status == "optimal" ? kExitCertified : kExitUncertified;
}

const bool kRegistered = RegisterSolveKind("similarity", &SolveSimilarityFile);

}  // namespace

}  // namespace certigeo::cli
