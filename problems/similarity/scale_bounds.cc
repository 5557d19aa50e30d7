#include "problems/similarity/scale_bounds.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace certigeo::similarity {

ScaleBounds::ScaleBounds(const SimilarityData& data)
    : n_(data.size()),
      two_eps_(2.0 * data.epsilon),
      scale_min_(data.scale_min),
      scale_max_(data.scale_max),
      du_(static_cast<size_t>(n_) * n_, 0.0),
      dv_(static_cast<size_t>(n_) * n_, 0.0) {
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      const double du = (data.source[i] - data.source[j]).norm();
      const double dv = (data.target[i] - data.target[j]).norm();
      du_[static_cast<size_t>(i) * n_ + j] = du_[static_cast<size_t>(j) * n_ + i] = du;
      dv_[static_cast<size_t>(i) * n_ + j] = dv_[static_cast<size_t>(j) * n_ + i] = dv;
    }
  }
}

ScaleInterval ScaleBounds::Pair(int i, int j) const {
  const size_t k = static_cast<size_t>(i) * n_ + j;
  const double du = du_[k];
  const double dv = dv_[k];
  ScaleInterval iv;
  // Slack against round-off in the distances: the bound must never cut a true inlier pair.
  const double slack = 1e-12 * (1.0 + dv + two_eps_);
  if (du <= 1e-15 * (1.0 + dv)) {
    // Coincident sources: the pair is compatible at every scale or at none.
    if (dv <= two_eps_ + slack) iv = {scale_min_, scale_max_};
    return iv;
  }
  iv.lo = std::max(scale_min_, (dv - two_eps_ - slack) / du);
  iv.hi = std::min(scale_max_, (dv + two_eps_ + slack) / du);
  return iv;
}

int ScaleBounds::MaxConsensusWith(int anchor, const std::vector<std::uint8_t>& allowed,
                                  const std::vector<int>& required, double* best_scale) const {
  ScaleInterval common{scale_min_, scale_max_};
  int required_others = 0;
  for (int r : required) {
    if (r == anchor) continue;
    const ScaleInterval iv = Pair(anchor, r);
    common.lo = std::max(common.lo, iv.lo);
    common.hi = std::min(common.hi, iv.hi);
    ++required_others;
  }
  if (common.empty()) return 0;
  // Sweep over interval endpoints; openings sort before closings at equal positions because the
  // intervals are closed.
  std::vector<std::pair<double, int>> events;
  events.reserve(2 * static_cast<size_t>(n_));
  std::vector<std::uint8_t> is_required(n_, 0);
  for (int r : required) is_required[r] = 1;
  for (int j = 0; j < n_; ++j) {
    if (j == anchor || !allowed[j] || is_required[j]) continue;
    const ScaleInterval iv = Pair(anchor, j);
    const double lo = std::max(iv.lo, common.lo);
    const double hi = std::min(iv.hi, common.hi);
    if (lo > hi) continue;
    events.emplace_back(lo, -1);  // -1 sorts first: an opening
    events.emplace_back(hi, +1);
  }
  std::sort(events.begin(), events.end());
  int count = 0, best = 0;
  double at = 0.5 * (common.lo + common.hi);
  for (const auto& [pos, kind] : events) {
    count -= kind;
    if (count > best) {
      best = count;
      at = pos;
    }
  }
  if (best_scale) *best_scale = at;
  return 1 + required_others + best;
}

std::vector<int> ScaleBounds::CompatibleAt(int anchor, double scale,
                                           const std::vector<std::uint8_t>& allowed) const {
  std::vector<int> out;
  for (int j = 0; j < n_; ++j) {
    if (j == anchor || !allowed[j]) continue;
    const ScaleInterval iv = Pair(anchor, j);
    if (iv.lo <= scale && scale <= iv.hi) out.push_back(j);
  }
  return out;
}

}  // namespace certigeo::similarity
