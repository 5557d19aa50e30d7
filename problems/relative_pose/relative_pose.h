// certigeo::relative_pose — maximum consensus essential matrix from two calibrated views
// (paper: Speciale et al. CVPR 2017, Sec. 5.3, 6.3, 7.3).
//
// With unit bearings f = normalize(K^-1 [u v 1]) in each view and the relative pose
// X2 = R X1 + t, |t| = 1, E = [t]x R, match i is an inlier iff |f2_i' E f1_i| <= epsilon.
// E is relaxed with the essential-matrix LMI 2 I4 + L(E) >= 0 (Eq. 26/27) plus the
// normalization the formulation needs; (R, t) is recovered from E with the cheirality check
// (the decomposition with the most points in front of both cameras).  The relaxation gives the
// root bound; the proof comes from a branch and bound over the two epipoles whose remaining
// degree of freedom is solved exactly per cell (epipole_search.h).
//
// This header is the module's public API (the CLI, `certigeo compare` and the Python bindings
// use only what is declared here).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace certigeo::relative_pose {

struct RelativePoseData {
  std::vector<Eigen::Vector2d> pixels1, pixels2;  ///< matched pixels in view 1 and view 2
  Eigen::Matrix3d K1 = Eigen::Matrix3d::Identity(), K2 = Eigen::Matrix3d::Identity();
  double epsilon = 0.004;                          ///< threshold on |f2' E f1|

  int size() const { return static_cast<int>(pixels1.size()); }
  /// Sizes (>= 5 matches, equal lengths), finiteness, epsilon > 0, valid K, and not a
  /// degenerate configuration (e.g. all matches with identical bearings, zero parallax
  /// everywhere). False + message otherwise.
  bool Validate(std::string* why) const;
  /// Unit bearings of view 1 / view 2.
  std::vector<Eigen::Vector3d> Bearings1() const;
  std::vector<Eigen::Vector3d> Bearings2() const;
};

/// X2 = R X1 + t with |t| = 1; E = [t]x R.
struct RelativePoseModel {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
};

/// |f2_i' E f1_i| per match (the inlier criterion's residual).
std::vector<double> AlgebraicErrors(const RelativePoseData& data, const Eigen::Matrix3d& E);
/// Sampson error in pixels per match (reported; not the criterion).
std::vector<double> SampsonErrorsPx(const RelativePoseData& data, const Eigen::Matrix3d& E);
/// The common inlier criterion: indices with |f2' E f1| <= epsilon, ascending.  Every method
/// in `certigeo compare` is scored with this function.
std::vector<int> InlierSet(const RelativePoseData& data, const Eigen::Matrix3d& E);

struct SolveOptions {
  double time_limit_s = 0.0;   ///< 0 = none; on expiry the best incumbent and proven bound
  int num_threads = 0;         ///< 0 = all cores
  std::int64_t max_nodes = 0;  ///< 0 = none
  std::uint64_t seed = 0;      ///< RANSAC seed of the incumbent search
  bool use_lmi = true;         ///< essential LMI (false: the paper's no-LMI baseline)
  bool faithful = false;       ///< the paper's big-M formulation with one global M (baseline)
  bool refine = true;          ///< LMI least squares on the inliers, then local refinement
  /// Branch and bound over rotations (Hartley & Kahl) instead of over the two epipoles
  /// (epipole_search.h).  Much slower; kept as an independent check of the default search.
  bool rotation_search = false;
};

struct SolveResult {
  std::string status;            ///< "optimal", "time_limit", "node_limit",
                                 ///< "numerical_trouble", "invalid_input"
  std::vector<int> inliers;      ///< 0-based, ascending; InlierSet(data, model.E)
  int num_inliers = 0;
  int upper_bound = 0;           ///< proven maximum consensus
  RelativePoseModel model;
  std::vector<double> algebraic_errors;
  std::vector<double> sampson_errors_px;
  std::int64_t nodes = 0;
  std::int64_t sdp_solves = 0, sdp_failures = 0;
  int ransac_inliers = 0;
  double time_s = 0.0;
  std::string message;
};

SolveResult SolveRelativePose(const RelativePoseData& data, const SolveOptions& options);

/// A synthetic two-view scene for tests, benchmarks and `certigeo compare` (deterministic in
/// `seed`): 640x480 cameras with f = 800, baseline 1, points at depth 4..8 seen by both,
/// Gaussian pixel noise `noise_px`, round(n * outlier_ratio) matches with pixels2 replaced by
/// uniform random pixels.  `truth.t` is unit length.
struct SyntheticScene {
  RelativePoseData data;
  RelativePoseModel truth;
  std::vector<int> planted_inliers;
};
SyntheticScene MakeSyntheticScene(int n, double outlier_ratio, double noise_px, double epsilon,
                                  std::uint64_t seed);

}  // namespace certigeo::relative_pose
