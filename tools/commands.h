// certigeo CLI — each subcommand registers itself on the root app.
//
// Exit codes shared by all subcommands:
//   0  a certified answer (optimal, or infeasible with a certificate)
//   1  the solver ran but could not certify (limits, numerical trouble)
//   2  bad input or usage (unreadable/malformed file, invalid options)
#pragma once

#include <CLI/CLI.hpp>

namespace certigeo::cli {

constexpr int kExitCertified = 0;
constexpr int kExitUncertified = 1;
constexpr int kExitBadInput = 2;

/// Registers `certigeo register-gps` (COLMAP model + GPS CSV).
void RegisterRegisterGpsCommand(CLI::App* app, int* exit_code);

/// Registers `certigeo solve` (problem files in JSON).
void RegisterSolveCommand(CLI::App* app, int* exit_code);

/// Registers `certigeo sdp`; *exit_code is set when it runs.
void RegisterSdpCommand(CLI::App* app, int* exit_code);
/// Registers `certigeo bench` (subcommands `sdp`, `similarity`); *exit_code is set when it runs.
void RegisterBenchCommand(CLI::App* app, int* exit_code);
/// Adds `similarity` to the `bench` app (called by RegisterBenchCommand).
void RegisterBenchSimilarityCommand(CLI::App* bench, int* exit_code);

}  // namespace certigeo::cli
