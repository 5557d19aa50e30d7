// certigeo CLI — each subcommand registers itself (tools/registry.h).
//
// Exit codes shared by all subcommands:
//   0  a certified answer (optimal, or infeasible with a certificate)
//   1  the solver ran but could not certify (limits, numerical trouble)
//   2  bad input or usage (unreadable/malformed file, invalid options)
#pragma once

#include <CLI/CLI.hpp>

#include "tools/registry.h"

namespace certigeo::cli {

constexpr int kExitCertified = 0;
constexpr int kExitUncertified = 1;
constexpr int kExitBadInput = 2;

}  // namespace certigeo::cli
