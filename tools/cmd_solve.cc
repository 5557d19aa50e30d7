// `certigeo solve PROBLEM.json`: solve a problem file to a certified optimum and print the
// result.  The solve is api::SolveProblem (shared with `batch` and Python); this file reads
// the file, maps the options and prints (JSON, or the kind's summary from tools/solve_*_kind.cc).
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "api/solve_problem.h"
#include "tools/commands.h"

namespace certigeo::cli::cmd_solve {

namespace {

struct SolveArgs {
  std::string file;
  bool json = false;
  api::SolveRequest request;
};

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
  const api::SolveResponse response = api::SolveProblem(problem, args.request);
  if (!response.error.empty()) {
    std::cerr << "certigeo solve: " << args.file << ": " << response.error << "\n";
  }
  if (response.outcome == api::Outcome::BadInput) {
    // Degenerate input found during the solve still has a result worth reading with --json.
    if (args.json && !response.result.is_null()) std::cout << response.result.dump(2) << "\n";
    return kExitBadInput;
  }
  const auto& printers = SolveKinds();
  const auto it = printers.find(problem["kind"].get<std::string>());
  if (args.json || it == printers.end()) {
    std::cout << response.result.dump(2) << "\n";
  } else {
    it->second(response.result);
  }
  return api::ExitCode(response.outcome);
}

void RegisterSolveCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SolveArgs>();
  std::string kinds;
  for (const std::string& kind : api::ProblemKinds()) {
    if (!kinds.empty()) kinds += ", ";
    kinds += kind;
  }
  std::string help = "Solve a problem file (JSON with a \"kind\": ";
  help += kinds;
  help += ") to a certified optimum";
  CLI::App* cmd = app->add_subcommand("solve", help);
  api::SolveRequest& r = args->request;
  cmd->add_option("file", args->file, "problem file (.json)")->required();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_option("--time-limit", r.time_limit_s, "time limit in seconds (0 = none)");
  cmd->add_flag("--no-lmi", r.no_lmi, "drop the structural LMI (paper's baseline)");
  cmd->add_flag("--no-scale-bounds", r.no_scale_bounds,
                "similarity: disable the pairwise scale-interval bounds (SDP relaxation only)");
  cmd->add_option("--formulation", r.formulation, "node relaxation: per_point or faithful")
      ->capture_default_str();
  cmd->add_option("--export-sdpa", r.export_sdpa, "write the root relaxation in SDPA format");
  cmd->add_option("--threads", r.threads, "worker threads (0 = all cores)");
  cmd->add_option("--seed", r.seed, "seed of the incumbent search");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredSolve = RegisterTopCommand("solve", &RegisterSolveCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_solve
