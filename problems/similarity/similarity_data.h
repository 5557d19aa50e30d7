// certigeo::similarity — the problem: maximum consensus of a 3-D similarity transform.
//
// Given pairs (u_i, v_i), find s in [scale_min, scale_max], R in SO(3), t maximizing the number
// of i with ||s R u_i + t - v_i|| <= epsilon (a distance in target units).  Typical use:
// SfM camera centres (u) against GPS positions in a local ENU frame (v).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace certigeo::similarity {

using Points = std::vector<Eigen::Vector3d>;

/// How the SDP node relaxation is written (the combinatorial bounds are the same for all).
enum class Formulation {
  PerPointBigM,   ///< SOC ||S u_i + t - v_i|| <= eps + M_i z_i, M_i per point (default)
  Faithful,       ///< the paper's Eq. 8: squared residual as a 4x4 LMI, one global M
};

/// Largest accepted problem: the pairwise scale tables take 16 bytes per ordered pair
/// (20000 pairs -> 6.4 GB); past it Validate fails with a clear message instead of running out
/// of memory.
constexpr int kMaxSimilarityPairs = 20000;

struct SimilarityData {
  Points source;                 ///< u_i
  Points target;                 ///< v_i
  double epsilon = 0.05;         ///< inlier threshold on ||s R u + t - v||
  double scale_min = 0.2;
  double scale_max = 5.0;

  int size() const { return static_cast<int>(source.size()); }
  /// Checks sizes (>= 3 pairs, at most kMaxSimilarityPairs, equal lengths), finiteness, epsilon > 0, 0 < scale_min <=
  /// scale_max, and that the source points are not all (nearly) collinear, where the rotation
  /// about the line is undetermined.  On failure returns false with a message in *why.
  bool Validate(std::string* why) const;
};

/// A similarity v = scale * R * u + t.
struct SimilarityModel {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& u) const { return scale * (R * u) + t; }
};

/// ||s R u_i + t - v_i|| for every i.
std::vector<double> Residuals(const SimilarityData& data, const SimilarityModel& model);
/// Indices with residual <= epsilon, ascending.
std::vector<int> InlierSet(const SimilarityData& data, const SimilarityModel& model);

/// Least-squares similarity (Umeyama) on the given indices, scale clamped to the range.
/// Returns false for fewer than 3 indices or a degenerate (collinear) subset.
bool FitSimilarity(const SimilarityData& data, const std::vector<int>& idx, SimilarityModel* out);

/// Nearest true similarity to a 3x3 matrix S (polar decomposition; scale = mean singular value,
/// clamped to the range) with translation t.
SimilarityModel ProjectToSimilarity(const Eigen::Matrix3d& S, const Eigen::Vector3d& t,
                                    double scale_min, double scale_max);

}  // namespace certigeo::similarity
