// certigeo::similarity — the branch-and-bound module (see bnb/problem_concept.h).
//
// Binary z_i = 1 (Fix::One) marks point i an outlier; the objective is the number of outliers.
// A node's bound is the strongest of:
//   - the scale-interval bound (scale_bounds.h), with every fixed inlier as an anchor;
//   - the SDP relaxation (relaxation.h), through the solver's safe lower bound only.
// Propagation fixes as outliers the free points whose best possible consensus cannot beat the
// incumbent.  The module never prunes on a failed SDP: a failed solve leaves the combinatorial
// bound, which is always valid.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/node.h"
#include "problems/similarity/relaxation.h"
#include "problems/similarity/scale_bounds.h"
#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity {

struct ModuleOptions {
  RelaxationOptions relaxation;
  bool use_sdp = true;            ///< solve the node SDP when the combinatorial bound does not prune
  bool use_scale_bounds = true;   ///< the pairwise scale-interval bounds and propagation
  int max_anchors = 16;           ///< fixed inliers tried as anchors per node
  /// The node SDP has one cone and one variable per remaining point and a dense Schur
  /// complement: past this many non-outlier points it costs seconds per node for a bound the
  /// scale intervals usually beat, so it is skipped.
  int sdp_max_points = 300;
  /// Preprocess() stops iterating at this time (its fixings so far stay valid).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

class SimilarityModule {
 public:
  using Model = SimilarityModel;
  static constexpr bool kIntegralObjective = true;

  SimilarityModule(const SimilarityData& data, const ModuleOptions& options);

  int NumBinaries() const { return data_.size(); }
  bnb::Evaluation<Model> Evaluate(const bnb::Node& node) const;
  std::vector<bnb::Fixing> Preprocess(double cutoff) const;

  /// The pairwise scale-interval tables (O(N^2) memory), shared with the incumbent search.
  const ScaleBounds& scale_bounds() const { return bounds_; }
  /// The root relaxation (all binaries free), e.g. for --export-sdpa.
  sdp::ConicProblem RootRelaxation() const;
  /// SDP solves that ended without a usable bound (counted for the report).
  std::int64_t sdp_failures() const { return sdp_failures_.load(); }
  std::int64_t sdp_solves() const { return sdp_solves_.load(); }

 private:
  struct ComboResult {
    int ub_consensus = 0;              // bound on the consensus in the subtree
    std::vector<int> value;            // per point: bound with that point inlier (-1: outlier)
    bool complete = true;              // false: stopped at the deadline, proves nothing
  };
  ComboResult Combinatorial(const std::vector<bnb::Fix>& state) const;
  std::optional<bnb::Incumbent<Model>> MakeIncumbent(const SimilarityModel& model) const;
  bnb::Evaluation<Model> EvaluateLeaf(const std::vector<int>& fixed_in, int outliers,
                                      bnb::Evaluation<Model> ev) const;

  const SimilarityData& data_;
  ModuleOptions options_;
  ScaleBounds bounds_;
  mutable std::atomic<std::int64_t> sdp_failures_{0};
  mutable std::atomic<std::int64_t> sdp_solves_{0};
};

}  // namespace certigeo::similarity
