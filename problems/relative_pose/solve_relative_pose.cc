// SolveRelativePose (relative_pose.h): RANSAC incumbent, certified branch and bound over the
// epipoles (or, on request, over rotations), then refinement on the certified inlier set.
#include <algorithm>
#include <chrono>

#include "bnb/thread_pool.h"
#include "problems/relative_pose/epipole_search.h"
#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/incumbent_search.h"
#include "problems/relative_pose/refinement.h"
#include "problems/relative_pose/relaxation.h"
#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/rotation_search.h"

namespace certigeo::relative_pose {

namespace {
constexpr int kRootSdpMaxMatches = 100;
}  // namespace

SolveResult SolveRelativePose(const RelativePoseData& data, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SolveResult res;
  if (!data.Validate(&res.message)) {
    res.status = "invalid_input";
    return res;
  }
  // The time limit covers everything; the incumbent search gets at most half of it.
  using Clock = std::chrono::steady_clock;
  const auto at = [&](double fraction) {
    return options.time_limit_s > 0
               ? start + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(fraction * options.time_limit_s))
               : Clock::time_point::max();
  };
  const RansacResult ransac = RansacEssential(data, options.seed, 5000, at(0.5));
  res.ransac_inliers = ransac.inliers;

  // Root bound from the SDP relaxation in E (relaxation.h); it closes the search on its own
  // only when the relaxation is tight, otherwise the epipole (or rotation) search carries the
  // proof.
  RelaxationOptions rel;
  rel.use_lmi = options.use_lmi;
  rel.faithful = options.faithful;
  // Past kRootSdpMaxMatches the nine root SDPs (one relaxed binary per match) cost seconds to
  // minutes and their bound is near-vacuous (docs/relative_pose.md): skip them.
  RootBound root;
  root.upper_bound = data.size();
  if (data.size() <= kRootSdpMaxMatches && Clock::now() < at(0.75)) {
    root = SolveRootRelaxation(data, rel);
  }
  res.sdp_solves = root.sdp_solves;
  res.sdp_failures = root.sdp_failures;

  const int threads = bnb::ThreadPool::ResolveThreadCount(options.num_threads);
  SearchResult search;  // what the search proved, whichever search ran
  if (root.upper_bound <= ransac.inliers) {
    search.complete = true;
    search.best = ransac.model;
    search.best_count = ransac.inliers;
    search.upper_bound = root.upper_bound;
  } else {
    double left = options.time_limit_s;
    if (options.time_limit_s > 0) {
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      left = std::max(1e-6, options.time_limit_s - used);
    }
    if (options.rotation_search) {
      RotationSearchOptions ro;
      ro.max_nodes = options.max_nodes;
      ro.time_limit_s = left;
      ro.num_threads = threads;
      search = SearchRotations(data, ransac.model, ro);
    } else {
      EpipoleSearchOptions eo;
      eo.max_nodes = options.max_nodes;
      eo.time_limit_s = left;
      eo.num_threads = threads;
      search = SearchEpipoles(data, ransac.model, eo);
    }
  }
  res.nodes = search.nodes;
  res.upper_bound = std::min(search.upper_bound, std::max(root.upper_bound, search.best_count));

  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  const std::vector<int> certified = InlierSet(data, search.best.E);
  RelativePoseModel model = SelectByCheirality(search.best.E, f1, f2, certified);
  if (options.refine) RefineOnInliers(data, certified, &model);
  res.model = model;
  res.inliers = InlierSet(data, model.E);
  // Refinement keeps every certified inlier; it may only add (which would contradict the
  // bound only if the bound were wrong).
  res.num_inliers = static_cast<int>(res.inliers.size());
  res.algebraic_errors = AlgebraicErrors(data, model.E);
  res.sampson_errors_px = SampsonErrorsPx(data, model.E);
  const bool proven = search.complete || res.upper_bound <= search.best_count;
  if (proven && res.num_inliers == res.upper_bound) {
    res.status = "optimal";
  } else if (proven) {
    res.status = "numerical_trouble";
    res.message = "the final model's consensus does not match the proven bound";
  } else if (search.hit_limit) {
    const bool nodes = options.max_nodes > 0 && search.nodes >= options.max_nodes;
    res.status = nodes ? "node_limit" : "time_limit";
    res.message = "search stopped before closing the gap";
  } else {
    res.status = "numerical_trouble";
    res.message = "search cells below the resolution limit could not be resolved";
  }
  res.upper_bound = std::max(res.upper_bound, res.num_inliers);
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace certigeo::relative_pose
