// certigeo compare — one tolerance for every method (see docs/compare.md, "Thresholds").
//
// Each module's InlierSet is the final score of every method; these conversions only set the
// peers' internal RANSAC thresholds so that each one searches with (approximately) the same
// tolerance as the criterion it is scored with.
//
// Absolute pose, criterion: reprojection error <= eps pixels.
//   OpenCV solvePnPRansac: eps pixels (the same quantity).
//   OpenGV (score 1 - cos angle between bearing and reprojected ray): 1 - cos(atan(eps / f)),
//   f the mean focal length.  Exact on the optical axis; off-axis a pixel spans a smaller angle
//   (about cos^2 of the field angle), so OpenGV is slightly looser there.
// Relative pose, criterion: |f2' E f1| <= eps, unit bearings, |t| = 1.
//   |f2' E f1| = sin(alpha) sin(delta), alpha the angle between t and R f1, delta the angle of f2
//   from the epipolar plane; with alpha near 90 degrees (sideways baseline), delta ~ eps.
//   OpenCV findEssentialMat (Sampson distance on normalized points, both images): the Sampson
//   distance is ~ |x2' E x1| / (sqrt(2) sin(alpha)), so the threshold is eps / sqrt(2) in
//   normalized units, i.e. f eps / sqrt(2) pixels.
//   OpenGV (score (1 - cos theta1) + (1 - cos theta2) after midpoint triangulation): the
//   midpoint splits delta ~ eps between the two rays, so 2 (1 - cos(eps / 2)).
// Similarity: OpenGV-style Euclidean distance, the criterion itself.
#pragma once

#include <algorithm>
#include <cmath>

namespace certigeo::bench {

/// OpenGV absolute-pose threshold (1 - cos) for a reprojection tolerance in pixels.
inline double OpengvAbsoluteThreshold(double epsilon_px, double focal_px) {
  return 1.0 - std::cos(std::atan(epsilon_px / focal_px));
}

/// OpenGV central relative-pose threshold for the algebraic tolerance |f2' E f1| <= eps.
inline double OpengvRelativeThreshold(double epsilon_algebraic) {
  return 2.0 * (1.0 - std::cos(0.5 * epsilon_algebraic));
}

/// OpenCV findEssentialMat threshold on normalized coordinates (focal 1) for |f2' E f1| <= eps.
inline double OpencvSampsonThresholdNormalized(double epsilon_algebraic) {
  return epsilon_algebraic / std::sqrt(2.0);
}

/// The algebraic relative-pose tolerance matching a Sampson tolerance of `px` pixels at focal f.
inline double RelativeEpsilonFromPixels(double px, double focal_px) {
  return std::sqrt(2.0) * px / focal_px;
}

/// RANSAC trials for confidence p with inlier ratio w and sample size s:
/// log(1 - p) / log(1 - w^s), clamped to [lo, hi].
inline int RansacTrialsNeeded(double inlier_ratio, int sample_size, double p, int lo, int hi) {
  const double ws = std::pow(std::clamp(inlier_ratio, 1e-6, 1.0), sample_size);
  if (ws >= 1.0 - 1e-15) return lo;
  const double k = std::log(1.0 - p) / std::log(1.0 - ws);
  if (!std::isfinite(k) || k > hi) return hi;
  return std::max(lo, static_cast<int>(std::ceil(k)));
}

}  // namespace certigeo::bench
