// `certigeo solve PROBLEM.json`: solve a problem file to a certified optimum and print the
// result.  Dispatches on "kind" to the handlers registered in tools/solve_*_kind.cc.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/commands.h"

namespace certigeo::cli {

namespace {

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
  const auto& kinds = SolveKinds();
  const auto it = kinds.find(kind);
  if (it != kinds.end()) return it->second(problem, args);
  std::string supported;
  for (const auto& entry : kinds) {
    if (!supported.empty()) supported += ", ";
    supported += entry.first;
  }
  std::cerr << "certigeo solve: " << args.file << ": unknown kind \"" << kind
            << "\" (supported: " << supported << ")\n";
  return kExitBadInput;
}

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

const bool kRegistered = RegisterTopCommand("solve", &RegisterSolveCommand);

}  // namespace

}  // namespace certigeo::cli
