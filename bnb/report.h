// certigeo::bnb — result of a branch-and-bound solve.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/stats.h"

namespace certigeo::bnb {

enum class Status : std::uint8_t {
  Optimal,           ///< LB >= UB - optimality_tol: the incumbent is a certified global optimum
  GapReached,        ///< search finished within abs_gap / rel_gap, but the gap is not closed
  NodeLimit,         ///< Options::max_nodes reached: anytime result
  TimeLimit,         ///< Options::time_limit_s reached: anytime result
  Infeasible,        ///< every node was infeasible: no feasible point exists
  Aborted,           ///< the progress callback returned false
  NumericalTrouble,  ///< finished, but unresolved nodes with bound below the cutoff remain
                     ///< (limits and Aborted take precedence: see stats.nodes_unresolved)
  InvalidInput,      ///< invalid options, NumBinaries() < 0 or malformed initial incumbent
};

const char* ToString(Status status);
/// snake_case name for JSON and command-line output ("optimal", "time_limit", ...).
const char* StatusKey(Status status);

/// Invariants, given valid module bounds: lower_bound <= optimum <= upper_bound; lower_bound is
/// the best bound proven so far (it never decreases during the search; with Optimal it may sit
/// up to optimality_tol below upper_bound); upper_bound is the incumbent's objective (+inf
/// without incumbent); gap = upper_bound - lower_bound, 0 when lower_bound >= upper_bound.
/// With Infeasible, lower_bound = upper_bound = +inf.  Every status but InvalidInput is
/// "usable": the incumbent, if any, is feasible (as far as the module's incumbents are).
template <class Model>
struct Report {
  Status status = Status::InvalidInput;
  std::optional<Incumbent<Model>> incumbent;
  double lower_bound = -std::numeric_limits<double>::infinity();
  double upper_bound = std::numeric_limits<double>::infinity();
  double gap = std::numeric_limits<double>::infinity();
  double rel_gap = std::numeric_limits<double>::infinity();  ///< gap / max(1, |upper_bound|)
  std::int64_t open_nodes = 0;        ///< queue size at the end (unresolved nodes not included)
  Stats stats;
  std::vector<TraceEntry> trace;      ///< only with Options::record_trace
  std::string message;                ///< why InvalidInput; empty otherwise

  bool IsOptimal() const { return status == Status::Optimal; }
  /// One line: status, bounds, gap, node counts, failures and time.
  std::string BriefReport() const;
};

/// The non-template body of Report::BriefReport().
std::string FormatBriefReport(Status status, double lower_bound, double upper_bound,
                              double gap, std::int64_t open_nodes, const Stats& stats);

template <class Model>
std::string Report<Model>::BriefReport() const {
  return FormatBriefReport(status, lower_bound, upper_bound, gap, open_nodes, stats);
}

}  // namespace certigeo::bnb
