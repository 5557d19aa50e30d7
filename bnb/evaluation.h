// certigeo::bnb — what a problem module returns for one node.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "bnb/node.h"

namespace certigeo::bnb {

/// A feasible solution.  `assignment` has one entry (0 or 1) per binary and `objective` is the
/// module's f(assignment); `model` is whatever else the module wants to return (a pose, ...).
/// The engine checks the size, the 0/1 entries and that objective is finite; it cannot check
/// feasibility, so the module answers for it.
template <class Model>
struct Incumbent {
  double objective = std::numeric_limits<double>::infinity();
  Model model{};
  std::vector<std::uint8_t> assignment;
};

enum class BoundStatus : std::uint8_t {
  Valid,       ///< lower_bound is a proven bound
  Infeasible,  ///< the subtree has no feasible z with f(z) < node.cutoff (bound = +inf)
  Failed,      ///< the bound could not be computed (numerical failure): nothing is proven
};

inline const char* ToString(BoundStatus status) {
  switch (status) {
    case BoundStatus::Valid: return "Valid";
    case BoundStatus::Infeasible: return "Infeasible";
    case BoundStatus::Failed: return "Failed";
  }
  return "?";
}

/// Result of Problem::Evaluate(node).  Contract, field by field:
///  - status/lower_bound: with Valid, lower_bound <= f(z) for every feasible z in the node's
///    subtree with f(z) < node.cutoff.  -inf is allowed; NaN counts as Failed.  The engine
///    combines it with the node's inherited bound (max), so it need not be monotone itself.
///  - incumbent: optional, accepted with any status.  It need not lie in the subtree.
///  - branch_var: a Free binary of the node to branch on, or -1.  -1 means "resolved": the
///    incumbent given here attains the bound.  The engine trusts only what it can check: the node
///    closes when its bound reaches the cutoff, otherwise the engine branches anyway (first Free
///    binary) and counts it in Stats::engine_branch_choices.  With Failed, -1 just means "no
///    preference".
///  - implied: fixings that hold for every feasible z of the subtree with f(z) < node.cutoff
///    (bound propagation).  Read only with Valid.  They are applied to the children; a fixing
///    that contradicts the node proves the subtree has nothing below the cutoff.
///  - At a leaf (no Free binary) return Infeasible, or Valid with lower_bound = f(z) together
///    with the incumbent for z.  A leaf the engine cannot close stays unresolved and the search
///    ends with Status::NumericalTrouble.
template <class Model>
struct Evaluation {
  BoundStatus status = BoundStatus::Failed;
  double lower_bound = -std::numeric_limits<double>::infinity();
  std::optional<Incumbent<Model>> incumbent;
  int branch_var = -1;
  std::vector<Fixing> implied;
};

}  // namespace certigeo::bnb
