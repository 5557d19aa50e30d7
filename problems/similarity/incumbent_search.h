// certigeo::similarity — finding good incumbents: RANSAC with local optimization, and a search
// guided by the pairwise scale intervals (it samples only among points compatible with an
// anchor at one scale, which stays effective at 97% outliers where plain RANSAC misses).
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "problems/similarity/scale_bounds.h"
#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity {

struct Candidate {
  SimilarityModel model;
  std::vector<int> inliers;   ///< InlierSet(data, model), verified
};

struct RansacOptions {
  int max_iterations = 20000;
  double confidence = 0.9999;
  std::uint64_t seed = 0;
};

/// Plain 3-point RANSAC (Umeyama fit per sample, scale range enforced), adaptive stopping,
/// then LocalOptimize on the best.  `iterations` receives the number of samples drawn.
Candidate RansacSimilarity(const SimilarityData& data, const RansacOptions& options,
                           int* iterations = nullptr);

/// Refits on the inlier set until it stops growing; keeps the model only when the consensus
/// does not decrease.
void LocalOptimize(const SimilarityData& data, Candidate* c);

/// For the `num_anchors` points with the largest stabbing bound, samples pairs among the points
/// compatible with the anchor at its best scale.  Deterministic for a seed.
/// Scoring the anchors costs O(N^2 log N); it stops at `deadline` and uses the anchors scored.
Candidate GuidedSearch(const SimilarityData& data, const ScaleBounds& bounds,
                       const std::vector<std::uint8_t>& allowed, int num_anchors,
                       int samples_per_anchor, std::uint64_t seed,
                       std::chrono::steady_clock::time_point deadline =
                           std::chrono::steady_clock::time_point::max());

}  // namespace certigeo::similarity
