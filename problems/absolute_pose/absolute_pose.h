// certigeo::absolute_pose — maximum consensus camera pose from 2D-3D matches (paper: Speciale
// et al. CVPR 2017, Sec. 5.1, 6.2; the exact pixel criterion below instead of its algebraic one).
//
// Given world points X_i, pixels x_i and intrinsics K, find a world-to-camera pose (R, t),
// R in SO(3), maximizing the number of inliers, where match i is an inlier iff
//
//     depth_i = (R X_i + t)_z > 0   and   || pi(K (R X_i + t)) - x_i || <= epsilon   (pixels),
//
// pi([a b c]) = [a/c, b/c].  With p = K (R X_i + t) and x_i = (u, v) this is the cone
// ||(p_1 - u p_3, p_2 - v p_3)|| <= epsilon p_3, linear in (R, t): a second-order cone, so the
// criterion is certified exactly (no algebraic surrogate).  The rotation is relaxed to the SO(3) orbitope
// I4 + L(R) >= 0 (Eq. 24/25); an optional prior adds R0'R + R'R0 >= 2 cos(theta) I (Lemma 5.3).
// The proof itself comes mostly from a search over camera centres (see docs/absolute_pose.md).
// Every certificate is relative to a camera-centre domain (CameraCenterBall below).
//
// This header is the module's public API (the CLI, `certigeo compare` and the Python bindings
// use only what is declared here).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace certigeo::absolute_pose {

/// The camera-centre domain of a certificate: C = -R' t with ||C - center|| <= radius.  "optimal"
/// means no pose with its camera centre in this ball has more inliers.  The default (no
/// camera_center_box given) is centred on the bounding box of the points with a radius of 2
/// half-diagonals, enlarged when needed to contain the RANSAC camera centre with a 50% margin;
/// a user box [lo, hi] becomes its circumscribing ball (so the certificate covers the box).
struct CameraCenterBall {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct AbsolutePoseData {
  std::vector<Eigen::Vector3d> points;   ///< X_i, world frame
  std::vector<Eigen::Vector2d> pixels;   ///< x_i, pixels (origin at the image corner)
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double epsilon = 2.0;                  ///< reprojection threshold in pixels
  std::optional<Eigen::Matrix3d> prior_R;///< prior rotation R0 (world-to-camera)
  double max_rotation_deg = 180.0;       ///< max angle between R and R0 (used with prior_R)
  /// Optional camera-centre box {lo, hi} (world frame); see CameraCenterBall.
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> camera_center_box;

  int size() const { return static_cast<int>(points.size()); }
  /// Sizes (>= 4 matches, equal lengths), finiteness, epsilon > 0, K upper triangular with
  /// positive focal lengths, prior_R a rotation, angle in (0, 180], box lo <= hi.
  /// False + message otherwise.
  bool Validate(std::string* why) const;
};

/// World-to-camera pose: x_cam = R X + t, x ~ K x_cam.
struct PoseModel {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

/// Reprojection error in pixels per match; +infinity when the depth is not positive.
std::vector<double> ReprojectionErrors(const AbsolutePoseData& data, const PoseModel& model);
/// The common inlier criterion (header comment): indices with positive depth and error <=
/// epsilon, ascending.  Every method in `certigeo compare` is scored with this function.
std::vector<int> InlierSet(const AbsolutePoseData& data, const PoseModel& model);

struct SolveOptions {
  double time_limit_s = 0.0;   ///< 0 = none; on expiry the best incumbent and proven bound
  int num_threads = 0;         ///< 0 = all cores
  std::int64_t max_nodes = 0;  ///< 0 = none
  std::uint64_t seed = 0;      ///< RANSAC seed of the incumbent search
  bool use_lmi = true;         ///< SO(3) orbitope LMI (false: the paper's no-LMI baseline)
  bool faithful = false;       ///< the paper's big-M formulation with one global M (baseline)
  bool refine = true;          ///< LMI least squares then NLopt reprojection refinement
  // Switches for measuring each bound (all on by default; off never changes the optimum).
  bool use_conflict_graph = true;  ///< pairwise subtended-angle conflicts: clique-cover bound,
                                   ///< propagation against the incumbent, preprocessing
  bool use_pair_cuts = true;       ///< the pairwise rotation cuts h'Rg >= c in the SDP
  bool use_sdp = true;             ///< solve the node SDP (off: combinatorial bounds only)
  bool use_pose_space = true;      ///< the camera-centre search with anchors (pose_space_bound.h)
  std::int64_t pose_space_boxes = 400000;  ///< its box budget per node
  bool use_anchor_proofs = true;   ///< preprocessing: prove RANSAC outliers outliers (needs
                                   ///< use_pose_space)
  int leaf_max_cubes = 20000;      ///< budget of the exact leaf decision (rotation cubes)
};

struct SolveResult {
  std::string status;            ///< "optimal" (gap closed and re-verified), "time_limit",
                                 ///< "node_limit", "numerical_trouble", "invalid_input"
  std::vector<int> inliers;      ///< 0-based, ascending; InlierSet(data, model)
  int num_inliers = 0;
  int upper_bound = 0;           ///< proven maximum consensus
  PoseModel model;               ///< final pose (refined when that keeps every inlier)
  std::vector<double> errors_px; ///< ReprojectionErrors(data, model)
  std::int64_t nodes = 0;
  std::int64_t sdp_solves = 0, sdp_failures = 0;
  int ransac_inliers = 0;        ///< consensus of the initial incumbent
  double time_s = 0.0;
  std::string message;
  CameraCenterBall domain;       ///< the camera-centre domain the certificate refers to
  bool on_domain_boundary = false;  ///< the final camera centre is (nearly) on the domain boundary
  std::int64_t conflict_edges = 0;  ///< pairs that cannot both be inliers (whole domain)
  std::int64_t pose_space_boxes = 0;  ///< boxes of the pose-space bound, all nodes
  int preprocess_fixings = 0;
};

/// Validates, then solves to a certified optimum (or as far as the limits allow).
SolveResult SolveAbsolutePose(const AbsolutePoseData& data, const SolveOptions& options);

/// A synthetic scene for tests, benchmarks and `certigeo compare` (deterministic in `seed`):
/// a 640x480 camera with f = 800, `n` points in front of it (depth 4..8), Gaussian pixel noise
/// `noise_px`, and round(n * outlier_ratio) matches replaced by uniform random pixels in the
/// image.  `truth` is the planted pose; `planted_inliers` the untouched matches.
struct SyntheticScene {
  AbsolutePoseData data;
  PoseModel truth;
  std::vector<int> planted_inliers;
};
SyntheticScene MakeSyntheticScene(int n, double outlier_ratio, double noise_px, double epsilon,
                                  std::uint64_t seed);

}  // namespace certigeo::absolute_pose
