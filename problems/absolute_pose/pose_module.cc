#include "problems/absolute_pose/pose_module.h"

#include <algorithm>
#include <cmath>

#include "problems/absolute_pose/incumbent_search.h"
#include "problems/absolute_pose/leaf_decision.h"
#include "problems/absolute_pose/pose_fit.h"
#include "problems/absolute_pose/pose_space_bound.h"
#include "bnb/thread_pool.h"
#include "sdp/certificate.h"
#include "sdp/solver.h"

namespace certigeo::absolute_pose {

PoseModule::PoseModule(const AbsolutePoseData& data, const CameraCenterBall& domain,
                       const ModuleOptions& options)
    : data_(data), options_(options), geo_(data, domain), graph_(data, geo_) {}

std::optional<bnb::Incumbent<PoseModel>> PoseModule::MakeIncumbent(const PoseModel& model) const {
  if (!model.R.allFinite() || !model.t.allFinite() || !InDomain(geo_.domain, model) ||
      !SatisfiesPrior(data_, model.R)) {
    return std::nullopt;
  }
  const std::vector<int> in = InlierSet(data_, model);
  if (in.empty()) return std::nullopt;
  bnb::Incumbent<PoseModel> inc;
  inc.model = model;
  inc.assignment.assign(data_.size(), 1);
  for (int i : in) inc.assignment[i] = 0;
  inc.objective = data_.size() - static_cast<double>(in.size());
  return inc;
}

namespace {

void KeepBest(std::optional<bnb::Incumbent<PoseModel>> c,
              std::optional<bnb::Incumbent<PoseModel>>* best) {
  if (c && (!*best || c->objective < (*best)->objective)) *best = std::move(c);
}

}  // namespace

double PoseModule::CombinatorialBound(const bnb::Node& node) const {
  const int n = data_.size();
  if (!options_.use_conflict_graph) return bnb::CountState(node, bnb::Fix::One);
  const int ub = graph_.ConsensusBound(node.state, nullptr);
  if (ub < 0) return HUGE_VAL;
  return n - ub;
}

bnb::Evaluation<PoseModel> PoseModule::Evaluate(const bnb::Node& node) const {
  const int n = data_.size();
  bnb::Evaluation<PoseModel> ev;
  ev.status = bnb::BoundStatus::Valid;
  std::vector<bnb::Fix> state = node.state;
  int ub_consensus = n - bnb::CountState(node, bnb::Fix::One);
  std::vector<int> value(n, 0);
  if (options_.use_conflict_graph) {
    std::vector<int> excluded;
    ub_consensus = graph_.ConsensusBound(state, &excluded);
    if (ub_consensus < 0) {
      ev.status = bnb::BoundStatus::Infeasible;  // two fixed inliers conflict
      return ev;
    }
    for (int j : excluded) {
      state[j] = bnb::Fix::One;
      ev.implied.push_back({j, bnb::Fix::One});
    }
    if (std::isfinite(node.cutoff)) {
      // A free match whose best consensus cannot beat the incumbent is an outlier in every
      // solution still needed.
      value = graph_.BoundWithEach(state, options_.deadline);
      for (int j = 0; j < n; ++j) {
        if (state[j] == bnb::Fix::Free && value[j] <= n - node.cutoff) {
          state[j] = bnb::Fix::One;
          ev.implied.push_back({j, bnb::Fix::One});
        }
      }
      ub_consensus = graph_.ConsensusBound(state, nullptr);
    }
  }
  std::vector<int> fixed_in, free_pts;
  int outliers = 0;
  for (int j = 0; j < n; ++j) {
    if (state[j] == bnb::Fix::Zero) fixed_in.push_back(j);
    if (state[j] == bnb::Fix::Free) free_pts.push_back(j);
    if (state[j] == bnb::Fix::One) ++outliers;
  }
  double lb = std::max<double>(outliers, n - ub_consensus);
  // Incumbent from the fixed inliers (P3P on a triple, then local optimization).
  std::vector<PoseModel> hints;
  if (fixed_in.size() >= 3) {
    PoseModel w;
    if (FindWitness(data_, geo_, fixed_in, {}, &w)) {
      Candidate c{w, InlierSet(data_, w)};
      LocalOptimize(data_, &c, &geo_.domain);
      hints.push_back(c.model);
      KeepBest(MakeIncumbent(c.model), &ev.incumbent);
    }
  }
  if (options_.pose_space_boxes > 0 && lb < node.cutoff) {
    // Consensus values <= target are not needed (f = n - consensus must stay below the cutoff).
    const int target = std::isfinite(node.cutoff)
                           ? static_cast<int>(std::floor(n - node.cutoff))
                           : -1;
    const PoseSpaceResult ps =
        PoseSpaceBound(data_, geo_, state, target, options_.pose_space_boxes, options_.deadline);
    boxes_ += ps.boxes;
    if (ps.best) {
      Candidate c{*ps.best, InlierSet(data_, *ps.best)};
      if (c.inliers.size() >= 3) LocalOptimize(data_, &c, &geo_.domain);
      KeepBest(MakeIncumbent(c.model), &ev.incumbent);
      hints.push_back(c.model);
    }
    lb = std::max<double>(lb, n - ps.upper_bound);
    if (ps.complete && free_pts.empty() && lb >= node.cutoff) {
      ev.status = bnb::BoundStatus::Infeasible;  // no pose makes every fixed inlier an inlier
      return ev;
    }
  }
  if (free_pts.empty()) {
    if (node.retry_count > 0) {  // the leaf decision is deterministic: a retry would repeat it
      ev.status = bnb::BoundStatus::Failed;
      return ev;
    }
    return EvaluateLeaf(fixed_in, outliers, hints, std::move(ev));
  }
  if (lb >= node.cutoff) {
    ev.lower_bound = lb;
    return ev;
  }
  std::vector<double> zval(n, 0.5);
  if (options_.use_sdp && static_cast<int>(fixed_in.size()) >= options_.sdp_min_fixed_inliers &&
      std::chrono::steady_clock::now() < options_.deadline) {
    RelaxationLayout layout;
    const sdp::ConicProblem relax = BuildRelaxation(data_, geo_, state, options_.relaxation, &layout);
    sdp::Settings settings;
    settings.y_bound = layout.y_bound;  // the safe lower bound below is then a proof
    if (node.retry_count > 0) settings.max_iter = 200;
    if (options_.deadline != std::chrono::steady_clock::time_point::max()) {
      settings.time_limit_s = std::max(
          1e-3, std::chrono::duration<double>(options_.deadline - std::chrono::steady_clock::now())
                    .count());
    }
    const sdp::Solution sol = sdp::Solve(relax, settings);
    ++sdp_solves_;
    if (sdp::MayDiscardAsInfeasible(sol, settings)) {
      ev.status = bnb::BoundStatus::Infeasible;  // no pose makes the fixed inliers inliers
      return ev;
    }
    if (std::isfinite(sol.cert.safe_lower_bound)) {
      lb = std::max(lb, outliers + sol.cert.safe_lower_bound);
    } else {
      ++sdp_failures_;
    }
    if (sol.y.size() == relax.num_vars() && sol.y.allFinite()) {
      for (int j : free_pts) zval[j] = sol.y[layout.z_var[j]];
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R(r, c) = sol.y[layout.r_var + 3 * r + c];
      }
      // Projected rotation; the translation rescaled by the same factor as R.
      const double s = std::max(1e-6, R.norm() / std::sqrt(3.0));
      Candidate c;
      c.model.R = ProjectToRotation(R);
      c.model.t = sol.y.segment<3>(layout.t_var) / s;
      c.inliers = InlierSet(data_, c.model);
      if (c.inliers.size() >= 3) LocalOptimize(data_, &c, &geo_.domain);
      KeepBest(MakeIncumbent(c.model), &ev.incumbent);
    }
  }
  ev.lower_bound = lb;
  // Branch on the free match most likely an inlier (smallest relaxed z, then the largest
  // conflict-graph value): its Zero child gains an anchor for the cuts and the conflicts.
  int best = -1;
  for (int j : free_pts) {
    if (best < 0 || zval[j] < zval[best] - 1e-9 ||
        (std::abs(zval[j] - zval[best]) <= 1e-9 && value[j] > value[best])) {
      best = j;
    }
  }
  ev.branch_var = best;
  return ev;
}

bnb::Evaluation<PoseModel> PoseModule::EvaluateLeaf(const std::vector<int>& fixed_in, int outliers,
                                                    const std::vector<PoseModel>& hints,
                                                    bnb::Evaluation<PoseModel> ev) const {
  ev.lower_bound = outliers;
  ev.branch_var = -1;
  if (fixed_in.empty()) return ev;  // every match an outlier: f = n, beaten by any incumbent
  PoseModel witness;
  ++sdp_solves_;
  switch (DecideInliers(data_, geo_, fixed_in, hints, options_.leaf_max_cubes, &witness,
                        nullptr, options_.deadline)) {
    case Decision::Feasible:
      KeepBest(MakeIncumbent(witness), &ev.incumbent);
      return ev;
    case Decision::Infeasible:
      ev.status = bnb::BoundStatus::Infeasible;
      return ev;
    case Decision::Undecided:
      break;
  }
  ++sdp_failures_;
  ev.status = bnb::BoundStatus::Failed;
  return ev;
}

std::vector<bnb::Fixing> PoseModule::Preprocess(double cutoff) const {
  std::vector<bnb::Fixing> fixings;
  if (!std::isfinite(cutoff)) return fixings;
  const int n = data_.size();
  std::vector<bnb::Fix> state(n, bnb::Fix::Free);
  auto fix_out = [&](int j) {
    state[j] = bnb::Fix::One;
    fixings.push_back({j, bnb::Fix::One});
  };
  // Conflict-graph fixings, iterated (each outlier fixed lowers the others' bounds).
  for (bool changed = options_.use_conflict_graph;
       changed && std::chrono::steady_clock::now() < options_.deadline;) {
    changed = false;
    const std::vector<int> value = graph_.BoundWithEach(state, options_.deadline);
    for (int j = 0; j < n; ++j) {
      if (state[j] == bnb::Fix::Free && value[j] <= n - cutoff) {
        fix_out(j);
        changed = true;
      }
    }
  }
  // Anchor proofs: j is an outlier of every pose that beats the incumbent when no pose with
  // centre in the domain has j and more than `target` other non-outlier matches as inliers.
  if (options_.pose_space_boxes <= 0 || options_.preprocess_boxes <= 0) return fixings;
  const int target = static_cast<int>(std::floor(n - cutoff));
  std::vector<int> order = options_.preprocess_order;
  if (order.empty()) {
    for (int j = 0; j < n; ++j) order.push_back(j);
  }
  // Anchors are proven in waves of kWave from one snapshot of the fixings, the proofs of a wave
  // in parallel: each proof is independent (~40-70 ms at N = 50), and a fixed wave size keeps
  // the fixings, the box counts and so the whole result independent of the thread count.
  constexpr std::size_t kWave = 4;
  bnb::ThreadPool pool(options_.preprocess_threads);
  std::size_t next = 0;
  while (next < order.size() && std::chrono::steady_clock::now() < options_.deadline) {
    if (n - bnb::CountState(bnb::Node{0, -1, 0, state}, bnb::Fix::One) <= target) break;
    std::vector<int> wave;
    while (next < order.size() && wave.size() < kWave) {
      const int j = order[next++];
      if (j >= 0 && j < n && state[j] == bnb::Fix::Free) wave.push_back(j);
    }
    std::vector<PoseSpaceResult> proofs(wave.size());
    pool.ParallelFor(static_cast<int>(wave.size()), [&](int k) {
      std::vector<bnb::Fix> anchored = state;
      anchored[wave[k]] = bnb::Fix::Zero;
      proofs[k] = PoseSpaceBound(data_, geo_, anchored, target, options_.preprocess_boxes,
                                 options_.deadline);
    });
    for (std::size_t k = 0; k < wave.size(); ++k) {
      boxes_ += proofs[k].boxes;
      if (proofs[k].complete && proofs[k].upper_bound <= target) fix_out(wave[k]);
    }
  }
  return fixings;
}

sdp::ConicProblem PoseModule::RootRelaxation() const {
  RelaxationLayout layout;
  return BuildRelaxation(data_, geo_, std::vector<bnb::Fix>(data_.size(), bnb::Fix::Free),
                         options_.relaxation, &layout);
}

}  // namespace certigeo::absolute_pose
