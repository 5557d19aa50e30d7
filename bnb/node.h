// certigeo::bnb — search-tree nodes: partial 0/1 assignments.
//
// The engine knows nothing about what a binary means.  Problem modules interpret Zero and One
// (the geometry modules read One as "point i is an outlier").
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace certigeo::bnb {

/// State of one binary in a node.
enum class Fix : std::uint8_t { Free, Zero, One };

const char* ToString(Fix fix);

/// A proven fixing z_var = value.  `value` must be Zero or One.
struct Fixing {
  int var = -1;
  Fix value = Fix::Free;
};

/// One node of the search tree: the subtree of all z in {0,1}^n that agree with `state`.
///
/// Invariants kept by the engine:
///  - state.size() == the problem's NumBinaries(); ids are unique and increase in creation order;
///  - `bound` is a valid lower bound on f(z) for every feasible z of the subtree with
///    f(z) < `cutoff` (-inf at the root); a child's bound is >= its parent's final bound;
///  - `cutoff` is the incumbent value minus the pruning tolerance when the node was popped
///    (+inf without incumbent).  Solutions with f(z) >= cutoff are not needed any more, so
///    bounds, infeasibility and fixings only have to hold for the solutions below it;
///  - `retry_count` is 0 on the first evaluation, k on the k-th retry after a numerical failure.
struct Node {
  std::int64_t id = 0;
  std::int64_t parent_id = -1;
  int depth = 0;
  std::vector<Fix> state;
  double bound = -std::numeric_limits<double>::infinity();
  double cutoff = std::numeric_limits<double>::infinity();
  int retry_count = 0;
};

/// Number of binaries of `node` in state `fix`.
int CountState(const Node& node, Fix fix);
/// Index of the first Free binary, or -1 when every binary is fixed.
int FirstFree(const std::vector<Fix>& state);
inline int FirstFree(const Node& node) { return FirstFree(node.state); }
/// True when 0 <= var < n and state[var] == Free.
bool IsFreeVar(const std::vector<Fix>& state, int var);

}  // namespace certigeo::bnb
