// Internal to api/: one solve function per problem kind (api/kind_<name>.cc).  A new problem
// module adds its function here and one row to the table in api/solve_problem.cc.
#pragma once

#include <nlohmann/json.hpp>

#include "api/solve_problem.h"

namespace certigeo::api::internal {

SolveResponse SolveSimilarityKind(const nlohmann::json& problem, const SolveRequest& request);
SolveResponse SolveAbsolutePoseKind(const nlohmann::json& problem, const SolveRequest& request);
SolveResponse SolveRelativePoseKind(const nlohmann::json& problem, const SolveRequest& request);
SolveResponse SolveTriangulationKind(const nlohmann::json& problem, const SolveRequest& request);

/// A BadInput response with a message.
inline SolveResponse Rejected(std::string why, nlohmann::json result = {}) {
  SolveResponse r;
  r.outcome = Outcome::BadInput;
  r.error = std::move(why);
  r.result = std::move(result);
  return r;
}

}  // namespace certigeo::api::internal
