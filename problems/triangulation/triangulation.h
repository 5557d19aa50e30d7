// certigeo::triangulation — certifiably optimal robust multiview triangulation by SDP
// relaxation (Härenstam-Nielsen et al., CVPR 2023).
//
// Given calibrated cameras (world-to-camera: x_cam = R X + t, x ~ K x_cam) and one pixel
// observation per camera, find X minimizing the truncated least-squares (TLS) cost
//
//     sum_i min( ||pi(K_i (R_i X + t_i)) - x_i||^2 , c_i ),   c_i = threshold_px_i^2  (px^2),
//
// a view being an inlier when its squared reprojection error is below c_i (and its depth is
// positive).  Relaxations: T (epipolar), TF (fractional), RT (robust epipolar), RTF (robust
// fractional); "auto" runs RT and falls back to RTF when RT is not tight (with two exact
// shortcuts first: RT's dual certificate for a local candidate, and the inlier-set route that
// bounds the TLS cost by non-robust T/TF relaxations on the few inlier sets that could beat
// the candidate; see SolveOptions).
//
// Certified means: the relaxed solution is rank one (lambda_2 / lambda_1 < rank_tol) AND the
// TLS cost of the recovered, refined point equals the relaxation's lower bound to cost_rel_tol.
// Otherwise the point comes from rounding and `certified` is false, with the bound and gap.
// "Rank one" is also met when the relaxation's optimum is exhibited as the rank-one lift of the
// point (dual certificate: KKT multipliers with a PSD slack; or, after a full solve whose
// interior-point solution has rank > 1 because the optimum is not unique, the lift checked
// feasible and attaining the bound); `eigenvalues` are then the lift's.  The bound is always a verified
// one (multipliers whose slack matrix is checked PSD, with a rigorous eigenvalue correction).
// T and TF are the non-robust relaxations: with them `cost`, `lower_bound` and `inliers` refer
// to the plain least-squares reprojection error over all views.
//
// This header is the module's public API (CLI, benchmarks, `triangulate-model`, Python).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::triangulation {

struct Camera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< world-to-camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

enum class Relaxation { T, TF, RT, RTF, Auto };
/// "t", "tf", "rt", "rtf", "auto" <-> enum; ParseRelaxation returns false on anything else.
bool ParseRelaxation(const std::string& name, Relaxation* out);
std::string RelaxationName(Relaxation r);

struct TriangulationProblem {
  std::vector<Camera> cameras;
  std::vector<Eigen::Vector2d> observations;  ///< one per camera, pixels (origin at the corner)
  std::vector<double> threshold_px;           ///< one per camera (c_i = threshold_px_i^2)
  Relaxation relaxation = Relaxation::Auto;
  /// A view is an inlier only when the point is in front of its camera (positive depth), as in
  /// COLMAP.  false = the paper's truncated least squares, which has no depth test (a point
  /// behind a camera is scored by its projection like any other); used to reproduce the
  /// paper's tightness figures like for like.  JSON: "cheirality" (default true).
  bool cheirality = true;

  int size() const { return static_cast<int>(cameras.size()); }
  /// >= 2 views, equal lengths, finite numbers, valid K (upper triangular, positive focal
  /// lengths), R a rotation, thresholds > 0, camera centres not all coincident (zero
  /// baseline: the depth is undetermined).  False + message otherwise.
  bool Validate(std::string* why) const;
};

struct SolveOptions {
  double rank_tol = 1e-6;       ///< lambda_2 / lambda_1 below this counts as rank one
  double cost_rel_tol = 1e-5;   ///< |cost - bound| / max(cost, 1) below this certifies
  bool refine = true;           ///< NLopt refinement of the reprojection error on the inliers
  bool dual_certificate_first = true;  ///< try local candidate + dual certificate before the SDP
  /// Fast path: alternating projections searching the candidate's (non-unique) multipliers for a
  /// PSD dual slack; each is one eigendecomposition of the relaxation's order (~1 ms at RT
  /// n = 30).  Typical certified problems need 1-45; past the cap the full SDP runs.
  int multiplier_search_iters = 60;
  /// Past this many constraints the full interior-point solve is not attempted (its dense
  /// Schur complement is m x m; RTF has ~51 n^2 constraints, so n > 14): without a dual
  /// certificate the result is then uncertified, with the multipliers' (valid) bound.  0 = no
  /// limit.
  int max_sdp_constraints = 6000;
  /// auto's inlier-set route (after RT's fast path): a point with outlier views O and inliers S
  /// costs sum_O c_i + (least squares on S), so enumerating the outlier sets small enough to
  /// beat the candidate, each bounded by the non-robust T (else TF) relaxation on its inliers
  /// or on a pair of them, bounds the TLS optimum.  Tried when at most this many sets need a
  /// bound (1 when every view is an inlier below the smallest truncation); 0 disables the route.
  int max_inlier_sets = 4096;
  /// The route gives up (and RT/RTF's full solves decide) past this many relaxation solves on
  /// inlier sets; the two-view bounds that settle most sets are not counted against it.
  int max_inlier_set_solves = 256;
  /// Relative gap at which the full interior-point solve stops.  The certificate never relies
  /// on it (the bound is re-derived from y; certifying needs rank one and cost = bound to
  /// cost_rel_tol), and RTF solves often stall just above 1e-8.  Measured: 1e-7 certifies the
  /// same as 1e-8 (stress seed 34: 294/300; kapture 1037/1039; Oxford first 150: 147) and cuts
  /// ~15% of the Oxford time; 1e-6 cuts 35% but loses 3% of the stress certificates (rank test).
  double sdp_tol_gap_rel = 1e-7;
  double time_limit_s = 0.0;    ///< 0 = none
  /// Threads of one full interior-point solve (sdp::Settings::threads; used only for Schur
  /// systems of order >= 1000, i.e. RTF from ~5 views): 0 = all cores.  Callers that solve
  /// several tracks at once set 1, so that the cores are not shared twice.
  int sdp_threads = 0;
  /// When nothing certifies, try the point on one view's ray (every other view truncated); it
  /// is returned when cheaper, and certified when it attains the bound (a track on which no two
  /// views agree).  Off in the tightness benchmark, which counts the relaxations' certificates.
  bool one_view_fallback = true;
};

struct TriangulationResult {
  std::string status;               ///< "certified", "not_tight", "numerical_error",
                                    ///< "invalid_input"; "heuristic" from TriangulateMlesac
  bool certified = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<int> inliers;         ///< 0-based view indices, ascending
  double cost = 0.0;                ///< TLS cost of `point`, px^2
  double lower_bound = 0.0;         ///< relaxation optimum (a valid lower bound), px^2
  double gap = 0.0;                 ///< cost - lower_bound (px^2)
  Relaxation relaxation_used = Relaxation::RT;  ///< certified: the one that certified; else the last tried
  std::vector<double> eigenvalues;  ///< top eigenvalues of the relaxed solution, descending
  std::vector<double> errors_px;    ///< reprojection error per view (inf behind the camera when
                                    ///< the problem's cheirality test is on)
  int sdp_iterations = 0;
  bool dual_certificate = false;    ///< certified without a full SDP solve
  double time_s = 0.0;
  std::string message;
};

/// Validates, then solves with problem.relaxation.
TriangulationResult Triangulate(const TriangulationProblem& problem, const SolveOptions& options);

/// The relaxation `r` (T, TF, RT or RTF; Auto means RT) of `problem` as the conic program the
/// solver sees (TF/RTF facially reduced, dependent rows removed), in scaled units: pixels map
/// by x -> (x - p) / f with f the largest focal length and p the mean principal point, and the
/// objective is measured in units of the mean truncation cost mean_i(c_i).  The SDPA-convention
/// optimum v of the returned problem (min c'y; csdp prints the same number) is the negative of
/// the relaxation's optimum, so in px^2
///     relaxation optimum = -v * (*objective_scale),   objective_scale = mean_i(c_i) > 0
/// (objective_scale may be null).  Exporting it gives other solvers exactly the SDP that
/// Triangulate() solves for that relaxation when its dual-certificate fast path does not apply.
sdp::ConicProblem BuildRelaxationSdp(const TriangulationProblem& problem, Relaxation r,
                                     double* objective_scale);

/// The TLS cost (px^2) of a point, and the per-view squared errors' inlier set.
double TlsCost(const TriangulationProblem& problem, const Eigen::Vector3d& X,
               std::vector<int>* inliers = nullptr);

/// Linear-eigen (DLT) triangulation on the given views (all if empty); false if degenerate.
bool TriangulateDlt(const TriangulationProblem& problem, const std::vector<int>& views,
                    Eigen::Vector3d* X);

/// The paper's exhaustive MLESAC baseline: every view pair triangulated with the two-view T
/// relaxation, scored by TLS, refined on its inliers; the best point.
TriangulationResult TriangulateMlesac(const TriangulationProblem& problem,
                                      const SolveOptions& options);

/// The simulation of the paper's Sec. 6.1 (deterministic in `seed`): n cameras on a sphere of
/// radius 2 looking at the origin, a point in the unit cube, Reichstag intrinsics (W = 2108,
/// H = 1162, f = 1012.0027, p = (1054, 581)), Gaussian noise sigma_px, `num_outliers` views
/// replaced by uniform image points, threshold 200 px.
struct SyntheticTrack {
  TriangulationProblem problem;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  std::vector<int> planted_inliers;
};
SyntheticTrack MakeSyntheticTrack(int n, int num_outliers, double sigma_px, std::uint64_t seed);

}  // namespace certigeo::triangulation
