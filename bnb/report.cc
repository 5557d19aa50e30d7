#include "bnb/report.h"

#include <cstdio>

namespace certigeo::bnb {

const char* StatusKey(Status status) {
  switch (status) {
    case Status::Optimal: return "optimal";
    case Status::GapReached: return "gap_reached";
    case Status::NodeLimit: return "node_limit";
    case Status::TimeLimit: return "time_limit";
    case Status::Infeasible: return "infeasible";
    case Status::Aborted: return "aborted";
    case Status::NumericalTrouble: return "numerical_trouble";
    case Status::InvalidInput: return "invalid_input";
  }
  return "?";
}

const char* ToString(Status status) {
  switch (status) {
    case Status::Optimal: return "Optimal";
    case Status::GapReached: return "GapReached";
    case Status::NodeLimit: return "NodeLimit";
    case Status::TimeLimit: return "TimeLimit";
    case Status::Infeasible: return "Infeasible";
    case Status::Aborted: return "Aborted";
    case Status::NumericalTrouble: return "NumericalTrouble";
    case Status::InvalidInput: return "InvalidInput";
  }
  return "?";
}

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Pruned: return "Pruned";
    case Outcome::Infeasible: return "Infeasible";
    case Outcome::Resolved: return "Resolved";
    case Outcome::Branched: return "Branched";
    case Outcome::Unresolved: return "Unresolved";
  }
  return "?";
}

std::string FormatBriefReport(Status status, double lower_bound, double upper_bound,
                              double gap, std::int64_t open_nodes, const Stats& s) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "B&B %s: LB %.9g UB %.9g gap %.3g | nodes %lld explored (pruned %lld, "
                "infeasible %lld, resolved %lld, branched %lld, unresolved %lld), %lld open | "
                "failures %lld (retries %lld, failed nodes %lld) | fixings %lld+%lld | %.3f s",
                ToString(status), lower_bound, upper_bound, gap,
                static_cast<long long>(s.nodes_explored),
                static_cast<long long>(s.nodes_pruned_by_bound),
                static_cast<long long>(s.nodes_infeasible),
                static_cast<long long>(s.nodes_resolved),
                static_cast<long long>(s.nodes_branched),
                static_cast<long long>(s.nodes_unresolved), static_cast<long long>(open_nodes),
                static_cast<long long>(s.numerical_failures), static_cast<long long>(s.retries),
                static_cast<long long>(s.failed_nodes),
                static_cast<long long>(s.fixings_preprocess),
                static_cast<long long>(s.fixings_propagation), s.time.total_s);
  return line;
}

}  // namespace certigeo::bnb
