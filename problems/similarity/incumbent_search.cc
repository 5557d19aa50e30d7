#include "problems/similarity/incumbent_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace certigeo::similarity {

namespace {

bool Better(const Candidate& a, const Candidate& b) { return a.inliers.size() > b.inliers.size(); }

// Fits the 3-point sample and scores it; false when degenerate or out of the scale range.
bool TrySample(const SimilarityData& data, int a, int b, int c, Candidate* out) {
  if (a == b || b == c || a == c) return false;
  SimilarityModel m;
  if (!FitSimilarity(data, {a, b, c}, &m)) return false;
  out->model = m;
  out->inliers = InlierSet(data, m);
  return true;
}

}  // namespace

void LocalOptimize(const SimilarityData& data, Candidate* c) {
  for (int round = 0; round < 10; ++round) {
    SimilarityModel refit;
    if (!FitSimilarity(data, c->inliers, &refit)) return;
    std::vector<int> in = InlierSet(data, refit);
    if (in.size() < c->inliers.size()) return;
    const bool grew = in.size() > c->inliers.size();
    c->model = refit;
    c->inliers = std::move(in);
    if (!grew) return;
  }
}

Candidate RansacSimilarity(const SimilarityData& data, const RansacOptions& options,
                           int* iterations) {
  const int n = data.size();
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Candidate best;
  int needed = options.max_iterations;
  int it = 0;
  for (; it < std::min(needed, options.max_iterations); ++it) {
    Candidate c;
    if (!TrySample(data, pick(rng), pick(rng), pick(rng), &c)) continue;
    if (Better(c, best)) {
      best = std::move(c);
      const double w = static_cast<double>(best.inliers.size()) / n;
      const double p_all = std::pow(w, 3.0);
      if (p_all >= 1.0) {
        needed = it + 1;
      } else if (p_all > 0.0) {
        needed = static_cast<int>(
            std::min<double>(options.max_iterations,
                             std::ceil(std::log(1.0 - options.confidence) / std::log(1.0 - p_all))));
      }
    }
  }
  if (iterations) *iterations = it;
  if (!best.inliers.empty()) LocalOptimize(data, &best);
  return best;
}

Candidate GuidedSearch(const SimilarityData& data, const ScaleBounds& bounds,
                       const std::vector<std::uint8_t>& allowed, int num_anchors,
                       int samples_per_anchor, std::uint64_t seed,
                       std::chrono::steady_clock::time_point deadline) {
  const int n = data.size();
  std::vector<std::pair<int, int>> score;  // (-bound, anchor): strongest anchors first
  std::vector<double> best_scale(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!allowed[i]) continue;
    if (std::chrono::steady_clock::now() >= deadline) break;
    score.emplace_back(-bounds.MaxConsensusWith(i, allowed, {}, &best_scale[i]), i);
  }
  std::sort(score.begin(), score.end());
  std::mt19937_64 rng(seed);
  Candidate best;
  const int anchors = std::min<int>(num_anchors, static_cast<int>(score.size()));
  for (int k = 0; k < anchors; ++k) {
    const int a = score[k].second;
    if (-score[k].first <= static_cast<int>(best.inliers.size())) break;  // cannot beat best
    const std::vector<int> pool = bounds.CompatibleAt(a, best_scale[a], allowed);
    if (pool.size() < 2) continue;
    std::uniform_int_distribution<size_t> pick(0, pool.size() - 1);
    for (int s = 0; s < samples_per_anchor; ++s) {
      Candidate c;
      if (!TrySample(data, a, pool[pick(rng)], pool[pick(rng)], &c)) continue;
      if (Better(c, best)) best = std::move(c);
    }
  }
  if (!best.inliers.empty()) LocalOptimize(data, &best);
  return best;
}

}  // namespace certigeo::similarity
