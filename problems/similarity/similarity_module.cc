#include "problems/similarity/similarity_module.h"

#include <algorithm>
#include <cmath>

#include "problems/similarity/incumbent_search.h"
#include "problems/similarity/minimax.h"
#include "problems/similarity/rotation_search.h"
#include "sdp/certificate.h"
#include "sdp/solver.h"

namespace certigeo::similarity {

SimilarityModule::SimilarityModule(const SimilarityData& data, const ModuleOptions& options)
    : data_(data), options_(options), bounds_(data) {}

SimilarityModule::ComboResult SimilarityModule::Combinatorial(
    const std::vector<bnb::Fix>& state) const {
  const int n = data_.size();
  ComboResult r;
  r.value.assign(n, -1);
  std::vector<std::uint8_t> allowed(n, 0);
  std::vector<int> fixed_in;
  int outliers = 0;
  for (int j = 0; j < n; ++j) {
    allowed[j] = state[j] != bnb::Fix::One;
    if (state[j] == bnb::Fix::Zero) fixed_in.push_back(j);
    if (state[j] == bnb::Fix::One) ++outliers;
  }
  const int trivial = n - outliers;
  if (!options_.use_scale_bounds) {
    for (int j = 0; j < n; ++j) r.value[j] = allowed[j] ? trivial : -1;
    r.ub_consensus = trivial;
    return r;
  }
  // One pass is O(N^2 log N): on large problems check the clock so that a time limit is kept
  // within a small margin (an interrupted pass proves nothing and is reported as such).
  const auto out_of_time = [&](int j) {
    return (j & 63) == 63 && std::chrono::steady_clock::now() >= options_.deadline;
  };
  if (fixed_in.empty()) {
    r.ub_consensus = 0;
    for (int j = 0; j < n; ++j) {
      if (out_of_time(j)) {
        r.complete = false;
        return r;
      }
      if (!allowed[j]) continue;
      r.value[j] = bounds_.MaxConsensusWith(j, allowed, {});
      r.ub_consensus = std::max(r.ub_consensus, r.value[j]);
    }
  } else {
    // Every fixed inlier is an inlier of every solution here: each one gives a valid bound.
    r.ub_consensus = trivial;
    const int anchors = std::min<int>(options_.max_anchors, static_cast<int>(fixed_in.size()));
    for (int a = 0; a < anchors; ++a) {
      r.ub_consensus =
          std::min(r.ub_consensus, bounds_.MaxConsensusWith(fixed_in[a], allowed, fixed_in));
    }
    for (int j = 0; j < n; ++j) {
      if (out_of_time(j)) {
        r.complete = false;
        return r;
      }
      if (state[j] == bnb::Fix::Free) r.value[j] = bounds_.MaxConsensusWith(j, allowed, fixed_in);
      if (state[j] == bnb::Fix::Zero) r.value[j] = r.ub_consensus;
    }
  }
  r.ub_consensus = std::min(r.ub_consensus, trivial);
  return r;
}

std::optional<bnb::Incumbent<SimilarityModel>> SimilarityModule::MakeIncumbent(
    const SimilarityModel& model) const {
  const std::vector<int> in = InlierSet(data_, model);
  if (in.empty()) return std::nullopt;
  bnb::Incumbent<SimilarityModel> inc;
  inc.model = model;
  inc.assignment.assign(data_.size(), 1);
  for (int i : in) inc.assignment[i] = 0;
  inc.objective = data_.size() - static_cast<double>(in.size());
  return inc;
}

namespace {

// Keeps the better (fewer outliers) of two optional incumbents.
void KeepBest(std::optional<bnb::Incumbent<SimilarityModel>> c,
              std::optional<bnb::Incumbent<SimilarityModel>>* best) {
  if (c && (!*best || c->objective < (*best)->objective)) *best = std::move(c);
}

}  // namespace

bnb::Evaluation<SimilarityModel> SimilarityModule::Evaluate(const bnb::Node& node) const {
  const int n = data_.size();
  bnb::Evaluation<SimilarityModel> ev;
  ev.status = bnb::BoundStatus::Valid;
  const ComboResult combo = Combinatorial(node.state);
  if (!combo.complete) {
    ev.status = bnb::BoundStatus::Failed;  // out of time: the node keeps its inherited bound
    return ev;
  }
  if (combo.ub_consensus <= 0) {
    ev.status = bnb::BoundStatus::Infeasible;  // the fixed inliers admit no common scale
    return ev;
  }
  // Propagation: a free point whose best consensus cannot exceed n - cutoff is an outlier in
  // every solution still needed.
  std::vector<bnb::Fix> state = node.state;
  if (std::isfinite(node.cutoff)) {
    for (int j = 0; j < n; ++j) {
      if (state[j] == bnb::Fix::Free && combo.value[j] <= n - node.cutoff) {
        state[j] = bnb::Fix::One;
        ev.implied.push_back({j, bnb::Fix::One});
      }
    }
  }
  std::vector<int> fixed_in;
  int outliers = 0;
  for (int j = 0; j < n; ++j) {
    if (state[j] == bnb::Fix::Zero) fixed_in.push_back(j);
    if (state[j] == bnb::Fix::One) ++outliers;
  }
  double lb = n - combo.ub_consensus;
  // Incumbent from the fixed inliers.
  if (fixed_in.size() >= 3) {
    Candidate c;
    if (FitSimilarity(data_, fixed_in, &c.model)) {
      c.inliers = InlierSet(data_, c.model);
      LocalOptimize(data_, &c);
      KeepBest(MakeIncumbent(c.model), &ev.incumbent);
    }
  }
  const bool leaf = std::none_of(state.begin(), state.end(),
                                 [](bnb::Fix f) { return f == bnb::Fix::Free; });
  if (leaf) {
    // The leaf decision is deterministic: a retry after Failed would only repeat it.
    if (node.retry_count > 0) {
      ev.status = bnb::BoundStatus::Failed;
      return ev;
    }
    return EvaluateLeaf(fixed_in, outliers, std::move(ev));
  }
  if (lb >= node.cutoff) {
    ev.lower_bound = lb;
    return ev;
  }
  if (options_.use_sdp && n - outliers <= options_.sdp_max_points &&
      std::chrono::steady_clock::now() < options_.deadline) {
    RelaxationLayout layout;
    const sdp::ConicProblem relax = BuildRelaxation(data_, state, options_.relaxation, &layout);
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
      // The relaxation contains every similarity making the fixed inliers inliers: none exists.
      ev.status = bnb::BoundStatus::Infeasible;
      return ev;
    }
    if (std::isfinite(sol.cert.safe_lower_bound)) {
      lb = std::max(lb, outliers + sol.cert.safe_lower_bound);
    } else {
      ++sdp_failures_;
    }
    if (sol.y.size() >= 12 && sol.y.allFinite()) {
      Eigen::Matrix3d S;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) S(r, c) = sol.y[layout.s_var + 3 * r + c];
      }
      const Eigen::Vector3d t(sol.y[layout.t_var], sol.y[layout.t_var + 1], sol.y[layout.t_var + 2]);
      Candidate c;
      c.model = ProjectToSimilarity(S, t, data_.scale_min, data_.scale_max);
      c.inliers = InlierSet(data_, c.model);
      if (!c.inliers.empty()) LocalOptimize(data_, &c);
      KeepBest(MakeIncumbent(c.model), &ev.incumbent);
    }
  }
  ev.lower_bound = lb;
  // Branch on the free point most likely to be an inlier: its Zero child gets a strong anchor.
  int best = -1;
  for (int j = 0; j < n; ++j) {
    if (state[j] != bnb::Fix::Free) continue;
    if (best < 0 || combo.value[j] > combo.value[best]) best = j;
  }
  ev.branch_var = best;
  return ev;
}

bnb::Evaluation<SimilarityModel> SimilarityModule::EvaluateLeaf(
    const std::vector<int>& fixed_in, int outliers, bnb::Evaluation<SimilarityModel> ev) const {
  // Every binary is fixed: the node is feasible iff one similarity makes all of fixed_in
  // inliers.  A local minimax fit proves "yes"; the relaxed minimax bound proves "no".
  ev.lower_bound = outliers;
  ev.branch_var = -1;
  SimilarityModel model;
  if (fixed_in.size() >= 3 && FitSimilarity(data_, fixed_in, &model)) {
    if (MinimaxFit(data_, fixed_in, &model) <= data_.epsilon) {
      KeepBest(MakeIncumbent(model), &ev.incumbent);
      return ev;
    }
  }
  // Exact decision by rotation search (complete up to its budget).
  ++sdp_solves_;
  RotationSearchOptions search;
  search.deadline = options_.deadline;
  switch (DecideCommonInliers(data_, fixed_in, search, &model)) {
    case Decision::Feasible:
      KeepBest(MakeIncumbent(model), &ev.incumbent);
      return ev;
    case Decision::Infeasible:
      ev.status = bnb::BoundStatus::Infeasible;
      return ev;
    case Decision::Undecided:
      break;
  }
  // Undecided: left to the engine as unresolved, so the result will not claim optimality.
  ++sdp_failures_;
  ev.status = bnb::BoundStatus::Failed;
  return ev;
}

std::vector<bnb::Fixing> SimilarityModule::Preprocess(double cutoff) const {
  std::vector<bnb::Fixing> fixings;
  if (!options_.use_scale_bounds || !std::isfinite(cutoff)) return fixings;
  const int n = data_.size();
  std::vector<bnb::Fix> state(n, bnb::Fix::Free);
  // Iterate: every outlier fixed shrinks the stabbing counts of the others.
  for (bool changed = true; changed && std::chrono::steady_clock::now() < options_.deadline;) {
    changed = false;
    const ComboResult combo = Combinatorial(state);
    if (!combo.complete) break;
    for (int j = 0; j < n; ++j) {
      if (state[j] == bnb::Fix::Free && combo.value[j] <= n - cutoff) {
        state[j] = bnb::Fix::One;
        fixings.push_back({j, bnb::Fix::One});
        changed = true;
      }
    }
  }
  return fixings;
}

sdp::ConicProblem SimilarityModule::RootRelaxation() const {
  RelaxationLayout layout;
  return BuildRelaxation(data_, std::vector<bnb::Fix>(data_.size(), bnb::Fix::Free),
                         options_.relaxation, &layout);
}

}  // namespace certigeo::similarity
