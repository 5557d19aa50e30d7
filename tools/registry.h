// Self-registration of CLI pieces, so that each problem module's commands live in their own
// file and adding a problem never edits a shared list.
//
// A file in tools/ registers itself at static-initialization time:
//
//   namespace {
//   int SolveMyKind(const nlohmann::json& problem, const certigeo::cli::SolveArgs& args);
//   const bool kRegistered = certigeo::cli::RegisterSolveKind("my_kind", &SolveMyKind);
//   }
//
// tools/*.cc are compiled straight into the executable (not a static library), so these
// registrations are never dropped by the linker.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace certigeo::cli {

/// Options of `certigeo solve` shared by every kind; a kind reads those that apply to it.
struct SolveArgs {
  std::string file;                     ///< the problem file (for messages)
  bool json = false;                    ///< print one JSON object instead of a summary
  double time_limit_s = 0.0;            ///< 0 = none
  bool no_lmi = false;                  ///< drop the structural LMI (paper's baseline)
  bool no_scale_bounds = false;         ///< similarity: no pairwise scale-interval bounds
  std::string formulation = "per_point";///< consensus kinds: per_point or faithful big-M
  std::string export_sdpa;              ///< write the (root) relaxation in SDPA format
  int threads = 0;                      ///< 0 = all cores
  std::uint64_t seed = 0;               ///< incumbent search seed
};

/// Solves one parsed problem file of a given "kind" and prints the result; returns the exit
/// code (kExitCertified / kExitUncertified / kExitBadInput, see tools/commands.h).
using SolveKindHandler = int (*)(const nlohmann::json& problem, const SolveArgs& args);

/// Adds a subcommand to `parent` (the root app, or `certigeo bench`); sets *exit_code on run.
using CommandRegistration = void (*)(CLI::App* parent, int* exit_code);

/// Registers a problem kind for `certigeo solve`; returns true (for a static initializer).
bool RegisterSolveKind(const std::string& kind, SolveKindHandler handler);
/// Registers a top-level subcommand (`certigeo NAME ...`).
bool RegisterTopCommand(const std::string& name, CommandRegistration registration);
/// Registers a subcommand of `certigeo bench` (`certigeo bench NAME ...`).
bool RegisterBenchCommand(const std::string& name, CommandRegistration registration);

/// The registered tables, keyed by name (std::map: help lists them in a stable order).
const std::map<std::string, SolveKindHandler>& SolveKinds();
const std::map<std::string, CommandRegistration>& TopCommands();
const std::map<std::string, CommandRegistration>& BenchCommands();

}  // namespace certigeo::cli
