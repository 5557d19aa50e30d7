// SolveAbsolutePose: incumbent search, certified branch and bound, refinement, re-verification.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "bnb/branch_and_bound.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/incumbent_search.h"
#include "problems/absolute_pose/pose_module.h"
#include "problems/absolute_pose/refine.h"
#include "problems/absolute_pose/solve_internal.h"

namespace certigeo::absolute_pose {

namespace {

bool KeepsAll(const AbsolutePoseData& data, const CameraCenterBall& domain, const PoseModel& m,
              const std::vector<int>& in) {
  if (!InDomain(domain, m) || !SatisfiesPrior(data, m.R)) return false;
  const std::vector<int> now = InlierSet(data, m);
  return std::includes(now.begin(), now.end(), in.begin(), in.end());
}

}  // namespace

CameraCenterBall ChooseDomain(const AbsolutePoseData& data, const Candidate* ransac) {
  if (data.camera_center_box) {
    return BallFromBox(data.camera_center_box->first, data.camera_center_box->second);
  }
  std::vector<Eigen::Vector3d> keep;
  if (ransac && !ransac->inliers.empty()) keep.push_back(CameraCenter(ransac->model));
  return DefaultDomain(data, keep);
}

ModuleOptions ToModuleOptions(const SolveOptions& options) {
  ModuleOptions mo;
  mo.relaxation.use_lmi = options.use_lmi;
  mo.relaxation.faithful = options.faithful;
  mo.relaxation.use_pair_cuts = options.use_pair_cuts;
  mo.use_sdp = options.use_sdp;
  mo.use_conflict_graph = options.use_conflict_graph;
  mo.leaf_max_cubes = options.leaf_max_cubes;
  mo.pose_space_boxes = options.use_pose_space ? options.pose_space_boxes : 0;
  if (!options.use_anchor_proofs) mo.preprocess_boxes = 0;
  mo.preprocess_threads = options.num_threads;
  return mo;
}

SolveResult SolveAbsolutePose(const AbsolutePoseData& data, const SolveOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SolveResult res;
  std::string why;
  if (!data.Validate(&why)) {
    res.status = "invalid_input";
    res.message = why;
    return res;
  }
  const int n = data.size();
  const Clock::time_point deadline =
      options.time_limit_s > 0.0
          ? start + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(options.time_limit_s))
          : Clock::time_point::max();
  RansacOptions ro;
  ro.seed = options.seed;
  ro.deadline = deadline;
  CameraCenterBall user_domain;
  if (data.camera_center_box) {
    user_domain = ChooseDomain(data, nullptr);
    ro.domain = &user_domain;
  }
  const Candidate ransac = RansacPose(data, ro);
  res.ransac_inliers = static_cast<int>(ransac.inliers.size());
  if (ransac.inliers.size() < 3 && Clock::now() > deadline) {
    // Out of time before any usable hypothesis: nothing proven, nothing found.
    res.status = "time_limit";
    res.upper_bound = n;
    res.model = ransac.model;
    res.inliers = InlierSet(data, res.model);
    res.num_inliers = static_cast<int>(res.inliers.size());
    res.errors_px = ReprojectionErrors(data, res.model);
    res.message = "the time limit expired during the initial RANSAC";
    res.time_s = std::chrono::duration<double>(Clock::now() - start).count();
    return res;
  }
  if (ransac.inliers.size() < 3) {
    res.status = "invalid_input";
    res.message =
        "no RANSAC hypothesis (P3P on sampled triples) puts 3 or more matches in front of the "
        "camera within epsilon" +
        std::string(data.camera_center_box ? " with its centre in camera_center_box" : "") +
        ": the points are behind the camera for every hypothesis, or the matches are degenerate";
    return res;
  }
  res.domain = ChooseDomain(data, &ransac);
  ModuleOptions mo = ToModuleOptions(options);
  mo.deadline = deadline;
  // Anchor proofs for the RANSAC outliers first: they are the matches to eliminate.
  for (int j = 0; j < n; ++j) {
    if (!std::binary_search(ransac.inliers.begin(), ransac.inliers.end(), j)) {
      mo.preprocess_order.push_back(j);
    }
  }
  const PoseModule module(data, res.domain, mo);
  res.conflict_edges = module.conflicts().num_edges();

  std::optional<bnb::Incumbent<PoseModel>> initial = module.MakeIncumbent(ransac.model);
  bnb::Options bo;
  if (options.time_limit_s > 0.0) {
    const double used = std::chrono::duration<double>(Clock::now() - start).count();
    bo.time_limit_s = std::max(1e-3, options.time_limit_s - used);
  }
  bo.num_threads = options.num_threads;
  bo.max_nodes = options.max_nodes;
  const bnb::Report<PoseModel> report = bnb::Solve(module, bo, initial);
  res.nodes = report.stats.nodes_explored;
  res.preprocess_fixings = static_cast<int>(report.stats.fixings_preprocess);
  res.sdp_solves = module.sdp_solves();
  res.sdp_failures = module.sdp_failures();
  res.pose_space_boxes = module.pose_space_boxes();
  res.upper_bound = std::isfinite(report.lower_bound)
                        ? n - static_cast<int>(std::ceil(report.lower_bound - 1e-9))
                        : n;
  PoseModel certified;
  std::vector<int> certified_in;
  if (report.incumbent) {
    certified = report.incumbent->model;
    certified_in = InlierSet(data, certified);
  }
  res.model = certified;
  if (options.refine && certified_in.size() >= 3) {
    PoseModel refined = certified;
    // Both polishes honour the deadline (the LMI solve alone took ~0.3 s at 545 inliers).
    if (LmiLeastSquares(data, module.geometry(), certified_in, &refined, deadline) &&
        KeepsAll(data, res.domain, refined, certified_in)) {
      res.model = refined;
    }
    refined = res.model;
    NloptRefine(data, certified_in, &refined, deadline);
    if (KeepsAll(data, res.domain, refined, certified_in)) res.model = refined;
  }
  // Re-verify the final pose with the common criterion.
  res.inliers = InlierSet(data, res.model);
  res.num_inliers = static_cast<int>(res.inliers.size());
  res.errors_px = ReprojectionErrors(data, res.model);
  const bool closed = report.IsOptimal() && res.num_inliers == res.upper_bound &&
                      InDomain(res.domain, res.model) && SatisfiesPrior(data, res.model.R);
  res.status = closed ? "optimal" : bnb::StatusKey(report.status);
  if (res.num_inliers > res.upper_bound) {
    res.status = "numerical_trouble";  // a true pose beat the "proven" maximum: never certify
    res.message = "the final pose has more inliers than the proven bound";
  } else if (!closed && report.IsOptimal()) {
    res.status = "numerical_trouble";
    res.message = "search closed but the final inlier set does not reach the bound";
  } else if (!closed && report.stats.nodes_unresolved > 0) {
    res.message = "some leaves could not be decided within the rotation-search budget";
  }
  const double dist = (CameraCenter(res.model) - res.domain.center).norm();
  res.on_domain_boundary = dist >= 0.99 * res.domain.radius;
  if (res.on_domain_boundary) {
    if (!res.message.empty()) res.message += "; ";
    res.message +=
        "the camera centre lies on the boundary of the domain: a larger camera_center_box may "
        "allow more inliers";
  }
  res.time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return res;
}

}  // namespace certigeo::absolute_pose
