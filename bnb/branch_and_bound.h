// certigeo::bnb — generic best-first branch and bound over binaries.
//
//   Report<Model> Solve(problem, options, initial_incumbent = nullopt)
//
// minimizes the module's objective over z in {0,1}^n.  The module (see problem_concept.h)
// bounds nodes; the engine owns the queue, pruning, global bounds, limits and statistics.
//
// Algorithm.  Repeat: if the best open node's bound reaches the cutoff (UB - tolerance), close
// everything and stop; otherwise pop up to batch_size nodes in queue order, evaluate them in
// parallel (each against the cutoff at pop time), then integrate the results one by one in pop
// order: update the incumbent, combine bounds (max with the inherited bound, rounded up for
// integral objectives), prune, apply fixings and branch.  All decisions happen in the serial
// integration step, so the search — nodes, bounds, incumbent, counters — is identical for every
// num_threads (time limits aside, which depend on the clock).
//
// Bounds.  Whatever a module proves may be relative to the node's cutoff (solutions at or
// above it are not needed).  The global lower bound is the minimum of the incumbent value, the
// open and unresolved nodes' bounds and, for each closed subtree, min(bound, the cutoff it was
// proven against); the report keeps the best value seen, so it never decreases.
//
// Numerical failures.  A Failed evaluation proves nothing: the node keeps its inherited bound
// (and its combinatorial bound, if any), is retried with retry_count = 1..max_retries, and is
// then branched (module's variable, else the first Free one).  A failed leaf cannot be branched:
// it stays unresolved, its bound keeps the global lower bound down and the search can only end
// with NumericalTrouble.  Every case is counted in Stats.
#pragma once

#include <optional>
#include <utility>

#include "bnb/engine.h"
#include "bnb/evaluation.h"
#include "bnb/node.h"
#include "bnb/options.h"
#include "bnb/problem_concept.h"
#include "bnb/report.h"
#include "bnb/stats.h"

namespace certigeo::bnb {

/// Solves `problem` to a certified optimum, or as far as the limits allow (anytime: the report
/// then holds the best incumbent and the proven global lower bound).  `initial`, if given, is a
/// feasible solution found elsewhere (e.g. RANSAC); it is trusted like a module incumbent.
/// Deterministic: identical inputs give identical reports (times aside) for any num_threads.
template <Problem P>
Report<typename P::Model> Solve(const P& problem, const Options& options,
                                std::optional<Incumbent<typename P::Model>> initial = {}) {
  return detail::Engine<P>(problem, options).Run(std::move(initial));
}

}  // namespace certigeo::bnb
