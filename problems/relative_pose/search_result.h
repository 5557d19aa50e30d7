// What a certified search over (R, t) established: shared by the epipole search (the default,
// epipole_search.h) and the rotation search (rotation_search.h).
#pragma once

#include <algorithm>
#include <cstdint>

#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

struct SearchResult {
  bool complete = false;   ///< every region resolved: upper_bound is proven
  int best_count = 0;      ///< consensus of `best` (the InlierSet formula)
  int upper_bound = 0;     ///< proven maximum (when complete) or largest open bound
  RelativePoseModel best;  ///< a true essential matrix of consensus best_count
  std::int64_t nodes = 0;  ///< regions (epipole cells, rotation cubes) bounded
  bool hit_limit = false;  ///< stopped by max_nodes / time_limit_s
};

/// Ends a search: `unresolved` is the largest bound of the regions left open because they were
/// too small to split (-1: none), `open_top` the largest bound still queued (-1: none).  The
/// search is complete only if it was not stopped and nothing unresolved can beat the incumbent.
inline void CloseSearch(int unresolved, int open_top, SearchResult* res) {
  res->complete = !res->hit_limit && unresolved <= res->best_count;
  res->upper_bound = std::max({res->best_count, unresolved, open_top});
}

}  // namespace certigeo::relative_pose
