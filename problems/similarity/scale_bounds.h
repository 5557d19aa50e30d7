// certigeo::similarity — combinatorial consensus bounds from pairwise scale intervals.
//
// If i and j are both inliers of a similarity with scale s, the triangle inequality gives
//   | ||v_i - v_j|| - s ||u_i - u_j|| | <= 2 eps,
// so s lies in an interval I_ij.  With i forced to be an inlier, the consensus is at most
// 1 + max_s #{j : s in I_ij} (1-D interval stabbing, O(N log N)).  These bounds hold for every
// true similarity with scale in [scale_min, scale_max]; they prune far more than the SDP
// relaxation on ordinary instances (see the measurements).
#pragma once

#include <cstdint>
#include <vector>

#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity {

struct ScaleInterval {
  double lo = 0.0;
  double hi = -1.0;
  bool empty() const { return lo > hi; }
};

class ScaleBounds {
 public:
  explicit ScaleBounds(const SimilarityData& data);

  int size() const { return n_; }
  /// I_ij intersected with the scale range (widened by a relative 1e-12 against round-off).
  ScaleInterval Pair(int i, int j) const;

  /// Upper bound on the consensus of any similarity (scale in range) for which `anchor` and all
  /// of `required` are inliers and only points with allowed[j] != 0 may be inliers.
  /// 0 when the required points are incompatible with the anchor.  If best_scale is given it
  /// receives a scale attaining the stabbing maximum.
  int MaxConsensusWith(int anchor, const std::vector<std::uint8_t>& allowed,
                       const std::vector<int>& required, double* best_scale = nullptr) const;

  /// Points j with allowed[j] whose pair interval with `anchor` contains `scale`.
  std::vector<int> CompatibleAt(int anchor, double scale,
                                const std::vector<std::uint8_t>& allowed) const;

 private:
  int n_ = 0;
  double two_eps_ = 0.0;
  double scale_min_ = 0.0, scale_max_ = 0.0;
  std::vector<double> du_, dv_;  // pairwise distances, row-major n x n
};

}  // namespace certigeo::similarity
