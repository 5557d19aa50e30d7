// The one entry point every front end shares: a problem as JSON in, the result as JSON out.
//
// `certigeo solve`, `certigeo batch`, the Python package and C++ users all go through
// SolveProblem(), so a result has the same fields wherever it comes from.  The JSON formats
// of each kind are documented in docs/<kind>.md; the result fields in docs/formats.md.
//
//   nlohmann::json problem = nlohmann::json::parse(file);   // {"kind": "similarity", ...}
//   certigeo::api::SolveRequest request;
//   request.time_limit_s = 10;
//   const certigeo::api::SolveResponse r = certigeo::api::SolveProblem(problem, request);
//   if (r.outcome == certigeo::api::Outcome::Certified) use(r.result["model"]);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace certigeo::api {

/// Solver options shared by every kind; a kind reads those that apply to it and rejects
/// (Outcome::BadInput) those that contradict it.
struct SolveRequest {
  double time_limit_s = 0.0;             ///< wall-clock limit, 0 = none
  int threads = 0;                       ///< worker threads of one solve, 0 = all cores
  std::uint64_t seed = 0;                ///< seed of the incumbent (RANSAC-like) search
  bool no_lmi = false;                   ///< drop the structural LMI (the paper's baseline)
  bool no_scale_bounds = false;          ///< similarity: no pairwise scale-interval bounds
  std::string formulation = "per_point"; ///< consensus kinds: "per_point" or "faithful" big-M
  std::string export_sdpa;               ///< if set, write the root relaxation (SDPA format)
};

/// What a solve established.  Maps onto the CLI's exit codes 0 / 1 / 2.
enum class Outcome {
  Certified,    ///< the result carries a verified optimality certificate
  Uncertified,  ///< solved, but no proof (time limit, numerical trouble, not tight)
  BadInput,     ///< the problem or the request is invalid; see SolveResponse::error
};

struct SolveResponse {
  Outcome outcome = Outcome::BadInput;
  /// The result object (status, inliers, bound, model, certificate, timings).  Empty when the
  /// input could not be parsed; may be filled for BadInput found during the solve (e.g.
  /// degenerate geometry), with "status": "invalid_input".
  nlohmann::json result;
  std::string error;  ///< why the input was rejected (BadInput only), without a file name
};

/// Solves one problem object.  Dispatches on its "kind" (ProblemKinds()).  Never throws on
/// bad data: malformed or degenerate input yields Outcome::BadInput and a message.
SolveResponse SolveProblem(const nlohmann::json& problem, const SolveRequest& request);

/// The supported values of "kind", sorted.
std::vector<std::string> ProblemKinds();

/// 0 / 1 / 2: the exit code of `certigeo solve` for an outcome.
int ExitCode(Outcome outcome);

/// "certified" / "uncertified" / "bad_input".
const char* ToString(Outcome outcome);

}  // namespace certigeo::api
