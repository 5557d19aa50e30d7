// `certigeo solve PROBLEM.json`: solve a problem file (dispatch on "kind") to a certified
// optimum and print the result.  Kinds so far: similarity.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"
#include "sdp/sdpa_io.h"
#include "tools/commands.h"

namespace certigeo::cli {

namespace {

struct SolveArgs {
  std::string file;
  bool json = false;
  double time_limit_s = 0.0;
  bool no_lmi = false;
  bool no_scale_bounds = false;
  std::string formulation = "per_point";
  std::string export_sdpa;
  int threads = 0;
  std::uint64_t seed = 0;
};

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

int Run(const SolveArgs& args) {
  std::ifstream in(args.file);
  if (!in) {
    std::cerr << "certigeo solve: cannot open " << args.file << "\n";
    return kExitBadInput;
  }
  nlohmann::json problem;
  try {
    problem = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    std::cerr << "certigeo solve: " << args.file << ": malformed JSON: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!problem.is_object() || !problem.contains("kind") || !problem["kind"].is_string()) {
    std::cerr << "certigeo solve: " << args.file << ": missing \"kind\"\n";
    return kExitBadInput;
  }
  const std::string kind = problem["kind"].get<std::string>();
  if (kind == "similarity") return SolveSimilarityFile(problem, args);
  std::cerr << "certigeo solve: " << args.file << ": unknown kind \"" << kind
            << "\" (supported: similarity)\n";
  return kExitBadInput;
}

}  // namespace

void RegisterSolveCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app->add_subcommand("solve", "Solve a problem file (JSON) to a certified optimum");
  cmd->add_option("file", args->file, "problem file (.json)")->required();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_option("--time-limit", args->time_limit_s, "time limit in seconds (0 = none)");
  cmd->add_flag("--no-lmi", args->no_lmi, "drop the scaled-rotation LMI (paper's baseline)");
  cmd->add_flag("--no-scale-bounds", args->no_scale_bounds,
                "disable the pairwise scale-interval bounds (SDP relaxation only)");
  cmd->add_option("--formulation", args->formulation, "node relaxation: per_point or faithful")
      ->capture_default_str();
  cmd->add_option("--export-sdpa", args->export_sdpa, "write the root relaxation in SDPA format");
  cmd->add_option("--threads", args->threads, "worker threads (0 = all cores)");
  cmd->add_option("--seed", args->seed, "seed of the incumbent search");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace certigeo::cli
