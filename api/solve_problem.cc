#include "api/solve_problem.h"

#include <exception>
#include <string>
#include <utility>

#include "api/kinds.h"

namespace certigeo::api {

namespace {

using KindSolver = SolveResponse (*)(const nlohmann::json&, const SolveRequest&);

struct KindEntry {
  const char* kind;
  KindSolver solve;
};

// Sorted by name (ProblemKinds() returns them in this order).
constexpr KindEntry kKinds[] = {
    {"absolute_pose", &internal::SolveAbsolutePoseKind},
    {"relative_pose", &internal::SolveRelativePoseKind},
    {"similarity", &internal::SolveSimilarityKind},
    {"triangulation", &internal::SolveTriangulationKind},
};

}  // namespace

SolveResponse SolveProblem(const nlohmann::json& problem, const SolveRequest& request) {
  if (!problem.is_object() || !problem.contains("kind") || !problem["kind"].is_string()) {
    return internal::Rejected("missing \"kind\" (a string naming the problem)");
  }
  if (!(request.time_limit_s >= 0.0)) return internal::Rejected("time limit must be >= 0");
  if (request.threads < 0) return internal::Rejected("threads must be >= 0");
  if (request.formulation != "per_point" && request.formulation != "faithful") {
    return internal::Rejected("formulation must be per_point or faithful");
  }
  const std::string kind = problem["kind"].get<std::string>();
  for (const KindEntry& entry : kKinds) {
    if (kind != entry.kind) continue;
    try {
      return entry.solve(problem, request);
    } catch (const std::exception& e) {
      // A solver bug must not take a whole batch down; it is reported, never certified.
      SolveResponse r;
      r.outcome = Outcome::Uncertified;
      r.error = std::string("internal error: ") + e.what();
      r.result = {{"status", "error"}, {"message", r.error}};
      return r;
    }
  }
  std::string supported;
  for (const KindEntry& entry : kKinds) {
    if (!supported.empty()) supported += ", ";
    supported += entry.kind;
  }
  std::string why = "unknown kind \"";
  why += kind;
  why += "\" (supported: ";
  why += supported;
  why += ")";
  return internal::Rejected(std::move(why));
}

std::vector<std::string> ProblemKinds() {
  std::vector<std::string> kinds;
  for (const KindEntry& entry : kKinds) kinds.emplace_back(entry.kind);
  return kinds;
}

int ExitCode(Outcome outcome) {
  switch (outcome) {
    case Outcome::Certified: return 0;
    case Outcome::Uncertified: return 1;
    case Outcome::BadInput: return 2;
  }
  return 2;
}

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Certified: return "certified";
    case Outcome::Uncertified: return "uncertified";
    case Outcome::BadInput: return "bad_input";
  }
  return "bad_input";
}

}  // namespace certigeo::api
