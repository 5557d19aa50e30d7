// Self-registration of CLI pieces, so that each problem module's commands live in their own
// file and adding a problem never edits a shared list.
//
// A file in tools/ registers itself at static-initialization time:
//
//   namespace certigeo::cli::solve_my_kind {   // named after the file (see below)
//   namespace {
//   void PrintMyKind(const nlohmann::json& result);   // the human summary of `solve`
//   const bool kRegisteredMyKind = RegisterSolveKind("my_kind", &PrintMyKind);
//   }  // namespace
//   }  // namespace certigeo::cli::solve_my_kind
//
// Solving itself is not the CLI's business: every kind is solved by api::SolveProblem
// (api/solve_problem.h), shared with `certigeo batch` and the Python package.
//
// tools/*.cc are compiled straight into the executable (not a static library), so these
// registrations are never dropped by the linker.  They are compiled as a unity build
// (cmake/certigeoUnity.cmake), several files in one translation unit, so each file keeps its
// internal names in a namespace of its own name.
#pragma once

#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace certigeo::cli {

/// Prints the human-readable summary of a solved problem of one kind (`certigeo solve`
/// without --json); kinds without one print their JSON.
using SolveKindHandler = void (*)(const nlohmann::json& result);

/// Adds a subcommand to `parent` (the root app, or `certigeo bench`); sets *exit_code on run.
using CommandRegistration = void (*)(CLI::App* parent, int* exit_code);

/// Registers the summary printer of a problem kind; returns true (for a static initializer).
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
