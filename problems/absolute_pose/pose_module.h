// certigeo::absolute_pose — the branch-and-bound module (see bnb/problem_concept.h).
//
// Binary z_i = 1 (Fix::One) marks match i an outlier; the objective is the number of outliers.
// A node's bound is the strongest of:
//   - the conflict-graph bound (conflict_graph.h): fixed inliers plus a clique cover of the
//     free matches compatible with them;
//   - the camera-centre search with anchors (pose_space_bound.h), and its anchor proofs in
//     Preprocess (a RANSAC outlier is fixed once no better pose can have it as an inlier);
//   - the SDP relaxation (relaxation.h), through the solver's safe lower bound only.
// Propagation fixes as outliers the free matches that conflict with a fixed inlier, and those
// whose best consensus cannot beat the incumbent.  A failed SDP never prunes.  Leaves are
// decided exactly (leaf_decision.h); an undecided leaf is left unresolved, so the search can
// then not end "optimal".  Every incumbent is a true pose with its camera centre in the domain
// (and within the rotation prior).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/node.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/conflict_graph.h"
#include "problems/absolute_pose/pose_geometry.h"
#include "problems/absolute_pose/relaxation.h"

namespace certigeo::absolute_pose {

struct ModuleOptions {
  RelaxationOptions relaxation;
  bool use_sdp = true;
  bool use_conflict_graph = true;
  int leaf_max_cubes = 20000;
  /// Pose-space bound (pose_space_bound.h) per node: box budget, 0 = off.
  std::int64_t pose_space_boxes = 400000;
  /// The node SDP is solved only with at least this many fixed inliers: before that the
  /// homogeneous cones leave it almost free (measured: root bound ~0).
  int sdp_min_fixed_inliers = 0;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Preprocess: matches tried as anchors, in this order (SolveAbsolutePose puts the RANSAC
  /// outliers first); each is fixed an outlier when the pose-space search with it as a required
  /// inlier proves that no pose beats the incumbent.  Empty: every match in index order.
  std::vector<int> preprocess_order;
  std::int64_t preprocess_boxes = 200000;  ///< box budget per anchor (0 = no anchor proofs)
  int preprocess_threads = 1;  ///< threads for the anchor proofs (0 = all cores)
};

class PoseModule {
 public:
  using Model = PoseModel;
  static constexpr bool kIntegralObjective = true;

  PoseModule(const AbsolutePoseData& data, const CameraCenterBall& domain,
             const ModuleOptions& options);

  int NumBinaries() const { return data_.size(); }
  bnb::Evaluation<Model> Evaluate(const bnb::Node& node) const;
  std::vector<bnb::Fixing> Preprocess(double cutoff) const;
  double CombinatorialBound(const bnb::Node& node) const;

  const PoseGeometry& geometry() const { return geo_; }
  const ConflictGraph& conflicts() const { return graph_; }
  /// The root relaxation (all binaries free), e.g. for --export-sdpa.
  sdp::ConicProblem RootRelaxation() const;
  std::int64_t sdp_failures() const { return sdp_failures_.load(); }
  std::int64_t sdp_solves() const { return sdp_solves_.load(); }
  std::int64_t pose_space_boxes() const { return boxes_.load(); }

  /// An incumbent for a pose (nullopt outside the domain or prior, or with no inlier).
  std::optional<bnb::Incumbent<Model>> MakeIncumbent(const PoseModel& model) const;

 private:
  bnb::Evaluation<Model> EvaluateLeaf(const std::vector<int>& fixed_in, int outliers,
                                      const std::vector<PoseModel>& hints,
                                      bnb::Evaluation<Model> ev) const;

  const AbsolutePoseData& data_;
  ModuleOptions options_;
  PoseGeometry geo_;
  ConflictGraph graph_;
  mutable std::atomic<std::int64_t> sdp_failures_{0};
  mutable std::atomic<std::int64_t> sdp_solves_{0};
  mutable std::atomic<std::int64_t> boxes_{0};
};

}  // namespace certigeo::absolute_pose
