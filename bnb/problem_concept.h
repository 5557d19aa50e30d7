// certigeo::bnb — what the engine needs from a problem module.
//
// The engine minimizes f(z) over z in {0,1}^n subject to the module's own feasibility rules; it
// never looks inside the problem.  The whole interface, written as an example module (the
// concepts below check it at compile time; Solve() in branch_and_bound.h requires Problem):
//
//   class MyModule {
//    public:
//     using Model = MyModel;   // what a solution is besides its 0/1 vector; movable
//
//     // Optional: f takes integer values only (e.g. a count of outliers).  Bounds are then
//     // rounded up, ceil(bound - 1e-9), which closes many more nodes.
//     static constexpr bool kIntegralObjective = true;
//
//     // n >= 0, constant during a solve.
//     int NumBinaries() const;
//
//     // Thread-safe and deterministic: a pure function of `node` (state, cutoff, retry_count);
//     // no result may depend on which thread runs it or on what ran before (caches must not
//     // change answers), or the thread-count independence is lost.  Called concurrently on
//     // different nodes.  Fields: see Evaluation in evaluation.h.  When node.retry_count > 0
//     // the previous attempt failed numerically: use stricter settings.
//     Evaluation<Model> Evaluate(const Node& node) const;
//
//     // Optional: called once before the search with the cutoff of the initial incumbent
//     // (+inf without one).  Every fixing must hold for all feasible z with f(z) < cutoff.
//     // Contradicting fixings prove that nothing below the cutoff exists.
//     std::vector<Fixing> Preprocess(double cutoff) const;
//
//     // Optional, cheap, thread-safe: a valid lower bound for the node's subtree (e.g. the
//     // number of One-fixed binaries).  Called before Evaluate; when it reaches node.cutoff the
//     // node is pruned without calling Evaluate.
//     double CombinatorialBound(const Node& node) const;
//   };
//
// Exceptions thrown by module functions propagate out of Solve().
#pragma once

#include <concepts>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/node.h"

namespace certigeo::bnb {

template <class P>
concept Problem = requires(const P& p, const Node& node) {
  typename P::Model;
  { p.NumBinaries() } -> std::convertible_to<int>;
  { p.Evaluate(node) } -> std::same_as<Evaluation<typename P::Model>>;
};

template <class P>
concept HasPreprocess = requires(const P& p, double cutoff) {
  { p.Preprocess(cutoff) } -> std::same_as<std::vector<Fixing>>;
};

template <class P>
concept HasCombinatorialBound = requires(const P& p, const Node& node) {
  { p.CombinatorialBound(node) } -> std::convertible_to<double>;
};

/// Satisfied when P::kIntegralObjective exists and is true.
template <class P>
concept HasIntegralObjective = requires { requires P::kIntegralObjective; };

}  // namespace certigeo::bnb
