#include "problems/relative_pose/rotation_search.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <queue>
#include <thread>

#include <Eigen/Geometry>

#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/sphere_consensus.h"

namespace certigeo::relative_pose {

namespace {

constexpr int kBatch = 8;

struct Cube {
  Eigen::Vector3d centre;
  double half = 0.0;
  int bound = 0;  // upper bound on the consensus of any rotation inside
  // Max-heap on the bound; among equal bounds the larger cube first (measured: fewer nodes
  // than diving, since wide cubes tighten every bound below them).
  bool operator<(const Cube& o) const {
    return bound < o.bound || (bound == o.bound && half < o.half);
  }
};

struct EvaluatedCube {
  int bound = -1;  // -1: cube holds no rotation (outside the pi-ball) or violates `required`
  int count = -1;  // consensus of the witness at the centre
  RelativePoseModel witness;
};

class Searcher {
 public:
  Searcher(const RelativePoseData& data, const RotationSearchOptions& options)
      : data_(data), options_(options), f1_(data.Bearings1()), f2_(data.Bearings2()) {}

  // `incumbent`: cubes whose bound cannot exceed it need no witness, and cubes that exceed it
  // are split anyway, so the sweep may stop early (the parent's bound is then kept).
  EvaluatedCube Evaluate(const Cube& cube, int incumbent = -1) const {
    EvaluatedCube out;
    // Every rotation has an angle-axis vector of norm <= pi: skip cubes entirely outside.
    const Eigen::Vector3d nearest = (cube.centre.cwiseAbs().array() - cube.half).max(0.0);
    if (nearest.norm() > std::numbers::pi) return out;
    const Eigen::Matrix3d R0 = RotationFromAngleAxis(cube.centre);
    const double b = 2.0 * std::sin(0.5 * std::min(std::numbers::pi, std::sqrt(3.0) * cube.half));
    const int n = data_.size();
    std::vector<Eigen::Vector3d> normals(n);
    for (int i = 0; i < n; ++i) normals[i] = (R0 * f1_[i]).cross(f2_[i]);
    if (!options_.required.empty()) return EvaluateRequired(R0, normals, b);
    const std::vector<double> width(n, data_.epsilon + b);
    const SphereConsensus ub = MaxBandConsensus(normals, width, 1e-12, incumbent);
    out.bound = ub.exact ? ub.count : cube.bound;
    if (out.bound > incumbent) out.witness = BestTranslation(data_, f1_, f2_, R0, &out.count);
    return out;
  }

 private:
  // With required matches the sphere problem becomes: max #bands containing t among points
  // inside every required band.  Duplicating each required band N+1 times makes a point outside
  // one of them lose to any point inside all of them; the count is then shifted back.
  EvaluatedCube EvaluateRequired(const Eigen::Matrix3d& R0, const std::vector<Eigen::Vector3d>& normals,
                             double b) const {
    EvaluatedCube out;
    const int n = data_.size();
    int nreq = 0;
    for (int i = 0; i < n; ++i) nreq += options_.required[i] ? 1 : 0;
    const int weight = n + 1;
    auto build = [&](double w, std::vector<Eigen::Vector3d>* nn, std::vector<double>* cc) {
      for (int i = 0; i < n; ++i) {
        const int copies = options_.required[i] ? weight : 1;
        for (int k = 0; k < copies; ++k) {
          nn->push_back(normals[i]);
          cc->push_back(w);
        }
      }
    };
    std::vector<Eigen::Vector3d> nn;
    std::vector<double> cc;
    build(data_.epsilon + b, &nn, &cc);
    const int raw = MaxBandConsensus(nn, cc, 1e-12).count;
    if (raw < nreq * weight) return out;  // no t satisfies every required match
    out.bound = raw - nreq * (weight - 1);
    nn.clear();
    cc.clear();
    build(data_.epsilon * (1.0 - 1e-9), &nn, &cc);
    const SphereConsensus at = MaxBandConsensus(nn, cc, 0.0);
    out.witness = ModelFromPose(R0, at.t);
    const std::vector<int> in = InlierSet(data_, out.witness.E);
    int have = 0;
    for (int i : in) have += options_.required[i] ? 1 : 0;
    out.count = have == nreq ? static_cast<int>(in.size()) : -1;
    return out;
  }

  const RelativePoseData& data_;
  const RotationSearchOptions& options_;
  std::vector<Eigen::Vector3d> f1_, f2_;
};

bool SatisfiesRequired(const std::vector<bool>& required, const std::vector<int>& in) {
  if (required.empty()) return true;
  int have = 0, need = 0;
  for (bool r : required) need += r ? 1 : 0;
  for (int i : in) have += required[i] ? 1 : 0;
  return have == need;
}

}  // namespace

RelativePoseModel BestTranslation(const RelativePoseData& data, const std::vector<Eigen::Vector3d>& f1,
                                  const std::vector<Eigen::Vector3d>& f2, const Eigen::Matrix3d& R,
                                  int* count) {
  std::vector<Eigen::Vector3d> normals(f1.size());
  for (size_t i = 0; i < f1.size(); ++i) normals[i] = (R * f1[i]).cross(f2[i]);
  // Bands shrunk a hair so the witness lies strictly inside them (rounding-safe).
  const std::vector<double> exact(f1.size(), data.epsilon * (1.0 - 1e-9));
  const SphereConsensus at = MaxBandConsensus(normals, exact, 0.0);
  const RelativePoseModel m = ModelFromPose(R, at.t);
  *count = CountInliers(f1, f2, m.E, data.epsilon);
  return m;
}

int CubeUpperBound(const RelativePoseData& data, const Eigen::Vector3d& centre, double half) {
  const RotationSearchOptions options;
  const Searcher searcher(data, options);
  return std::max(0, searcher.Evaluate({centre, half, data.size()}).bound);
}

RotationSearchResult SearchRotations(const RelativePoseData& data,
                                     const RelativePoseModel& incumbent,
                                     const RotationSearchOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  RotationSearchResult res;
  // Only a true essential matrix may be the incumbent: rebuild E from (R, t).
  res.best = ModelFromPose(incumbent.R, incumbent.t);
  const std::vector<int> in0 = InlierSet(data, res.best.E);
  res.best_count = SatisfiesRequired(options.required, in0) ? static_cast<int>(in0.size()) : -1;
  const Searcher searcher(data, options);
  std::priority_queue<Cube> open;
  open.push({Eigen::Vector3d::Zero(), std::numbers::pi, data.size()});
  int open_max = -1;  // largest bound of cubes left unresolved (too small to split)
  const int threads = std::max(1, options.num_threads);
  std::vector<Cube> batch;
  std::vector<EvaluatedCube> results;
  while (!open.empty()) {
    if (open.top().bound <= res.best_count) break;  // max-heap: nothing left can improve
    const bool out_of_nodes = options.max_nodes > 0 && res.nodes >= options.max_nodes;
    const bool out_of_time =
        options.time_limit_s > 0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > options.time_limit_s;
    if (out_of_nodes || out_of_time) {
      res.hit_limit = true;
      break;
    }
    // Split the best kBatch cubes into octants and bound the children (in parallel; the batch
    // does not depend on the thread count, so neither does the search).
    batch.clear();
    while (!open.empty() && open.top().bound > res.best_count &&
           static_cast<int>(batch.size()) < 8 * kBatch) {
      const Cube c = open.top();
      open.pop();
      if (c.half < options.min_half) {
        open_max = std::max(open_max, c.bound);
        continue;
      }
      const double h = 0.5 * c.half;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
        batch.push_back({c.centre + h * s, h, c.bound});
      }
    }
    results.assign(batch.size(), EvaluatedCube{});
    const int threshold = res.best_count;  // fixed per batch: deterministic for any threads
    // One cube costs O(N^2 log N): on large N a batch alone can outlast the time limit, so each
    // cube checks the clock; a cube not bounded in time keeps its parent's bound (valid).
    std::vector<std::uint8_t> skipped(batch.size(), 0);
    const auto evaluate = [&](size_t k) {
      if (options.time_limit_s > 0 &&
          std::chrono::duration<double>(Clock::now() - start).count() > options.time_limit_s) {
        skipped[k] = 1;
        return;
      }
      results[k] = searcher.Evaluate(batch[k], threshold);
    };
    auto work = [&](int tid) {
      for (size_t k = tid; k < batch.size(); k += threads) evaluate(k);
    };
    if (threads == 1 || batch.size() < 16) {
      for (size_t k = 0; k < batch.size(); ++k) evaluate(k);
    } else {
      std::vector<std::thread> pool;
      for (int tid = 0; tid < threads; ++tid) pool.emplace_back(work, tid);
      for (auto& th : pool) th.join();
    }
    res.nodes += static_cast<std::int64_t>(batch.size());
    // Incumbent updates in batch order: deterministic for any thread count.
    for (size_t k = 0; k < batch.size(); ++k) {
      if (results[k].count > res.best_count) {
        res.best_count = results[k].count;
        res.best = results[k].witness;
      }
    }
    for (size_t k = 0; k < batch.size(); ++k) {
      if (skipped[k]) {
        res.hit_limit = true;
        open.push(batch[k]);  // unresolved: its inherited bound stays in the global bound
        continue;
      }
      // A child's bound never exceeds its parent's (both are valid; keep the smaller).
      const int bound = std::min(results[k].bound, batch[k].bound);
      if (bound > res.best_count) open.push({batch[k].centre, batch[k].half, bound});
    }
  }
  CloseSearch(open_max, open.empty() ? -1 : open.top().bound, &res);
  return res;
}

}  // namespace certigeo::relative_pose
