// certigeo compare — one problem instance solved by certigeo and every peer, each scored with
// the module's InlierSet (the common criterion) and compared with the ground truth.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/compare_peer.h"

namespace certigeo::bench {

/// One method on one instance.
struct MethodOutcome {
  std::string method;          ///< "certigeo", "opengv", "opencv"
  bool ok = false;             ///< a model was returned (otherwise 0 inliers, errors NaN)
  std::string status;          ///< certigeo: its status; peers: "ok" or "failed"
  bool certified = false;      ///< certigeo status "optimal" (never true for peers)
  int inliers = 0;             ///< |InlierSet(data, model)|
  int upper_bound = -1;        ///< certigeo's proven maximum (-1 for peers)
  double rot_err_deg = 0.0;    ///< angle(R_est R_gt'), NaN without ground truth / model
  double trans_err = 0.0;      ///< see TranslationErrorName
  double time_s = 0.0;
  int iterations = 0;          ///< RANSAC iterations (0 when the library does not say)
  int iteration_cap = 0;
  std::int64_t nodes = 0;      ///< certigeo branch-and-bound nodes
  /// Absolute pose peers: the camera centre lies outside the ball certigeo's certificate
  /// covers (SolveResult::domain), so more inliers there do not contradict "optimal".
  bool outside_certified_domain = false;
  std::string message;
};

/// One instance: every method, certigeo first.
struct TrialOutcome {
  std::string problem;         ///< "absolute_pose", "relative_pose", "similarity"
  std::string label;           ///< "synthetic" or the real-data case name
  double outlier_ratio = 0.0;  ///< nominal (synthetic) or the measured planted ratio
  int trial = 0;
  std::uint64_t seed = 0;
  int n = 0;
  int planted_inliers = -1;    ///< -1 when unknown
  std::vector<MethodOutcome> methods;

  const MethodOutcome& Certigeo() const { return methods.front(); }
  /// The most inliers any peer found (0 without peers).
  int BestPeerInliers() const;
  /// The same over peers whose model lies inside certigeo's certified domain.
  int BestPeerInliersInDomain() const;
};

/// "camera centre error" (absolute pose, scene units), "translation angle (deg)" (relative
/// pose), "translation error" = |t - t_gt| (similarity).
const char* TranslationErrorName(const std::string& problem);

struct CertigeoRunOptions {
  double time_limit_s = 10.0;  ///< per solve
  int threads = 1;
  std::uint64_t seed = 0;
};

TrialOutcome CompareAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                 const std::optional<absolute_pose::PoseModel>& truth,
                                 const CertigeoRunOptions& cg, const PeerOptions& peers);
TrialOutcome CompareRelativePose(const relative_pose::RelativePoseData& data,
                                 const std::optional<relative_pose::RelativePoseModel>& truth,
                                 const CertigeoRunOptions& cg, const PeerOptions& peers);
TrialOutcome CompareSimilarity(const similarity::SimilarityData& data,
                               const std::optional<similarity::SimilarityModel>& truth,
                               const CertigeoRunOptions& cg, const PeerOptions& peers);

}  // namespace certigeo::bench
