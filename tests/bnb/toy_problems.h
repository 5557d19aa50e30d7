// Toy problem modules for the engine tests: no geometry, cheap valid bounds, brute force checks.
//
//  - MaxFeasibleSubsystem: constraints a_i x <= b_i on x in [-1, 1]; z_i = 1 removes constraint
//    i; minimize the number removed.  Integral objective.  Node bound: #removed + #free
//    constraints disjoint from the kept ones' interval.  Heuristic: the interval's midpoint.
//  - Knapsack: maximize value under a weight cap, i.e. minimize -value.  Real objective.
//    Node bound: Dantzig's fractional LP bound.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bnb/branch_and_bound.h"

namespace certigeo::bnb::toy {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Seed from the running test's name (PoseLib test_rng.h): reruns and reorders are stable.
inline std::uint64_t TestSeed(std::uint64_t salt = 0) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  std::uint64_t h = 1469598103934665603ull ^ salt;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// FNV-1a of a node's state: a deterministic "random" choice per node.
inline std::uint64_t StateHash(const Node& node) {
  std::uint64_t h = 1469598103934665603ull;
  for (Fix f : node.state) h = (h ^ static_cast<std::uint64_t>(f)) * 1099511628211ull;
  return h;
}

/// Brute force over all subsets of n <= 20 binaries.
template <class F>
double MinOverAssignments(int n, F objective) {
  double best = kInfinity;
  std::vector<std::uint8_t> z(n);
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    for (int i = 0; i < n; ++i) z[i] = static_cast<std::uint8_t>((mask >> i) & 1u);
    best = std::min(best, objective(z));
  }
  return best;
}

struct Interval {
  double lo = -1.0;
  double hi = 1.0;
  bool Empty() const { return lo > hi; }
  bool Contains(double x) const { return lo <= x && x <= hi; }
  Interval Intersect(const Interval& o) const {
    return {std::max(lo, o.lo), std::min(hi, o.hi)};
  }
  bool Meets(const Interval& o) const { return !Intersect(o).Empty(); }
};

class MaxFeasibleSubsystem {
 public:
  using Model = double;  // the point x
  static constexpr bool kIntegralObjective = true;

  /// Random instance: a_i in +-[0.2, 1], b_i / |a_i| in [-0.6, 0.6]; about 1 in 15 constraints
  /// reads 0 x <= b < 0 (never satisfiable).
  static MaxFeasibleSubsystem Random(int n, std::mt19937_64& rng, bool propagate = false) {
    std::uniform_real_distribution<double> mag(0.2, 1.0), off(-0.6, 0.6);
    std::uniform_int_distribution<int> kind(0, 14);
    std::vector<double> a(n), b(n);
    for (int i = 0; i < n; ++i) {
      const int k = kind(rng);
      a[i] = k == 0 ? 0.0 : (k % 2 ? 1.0 : -1.0) * mag(rng);
      b[i] = k == 0 ? -0.5 : off(rng) * std::abs(a[i]);
    }
    return MaxFeasibleSubsystem(a, b, propagate);
  }

  MaxFeasibleSubsystem(const std::vector<double>& a, const std::vector<double>& b,
                       bool propagate)
      : propagate_(propagate) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      Interval s;
      if (a[i] > 0) s.hi = std::min(1.0, b[i] / a[i]);
      if (a[i] < 0) s.lo = std::max(-1.0, b[i] / a[i]);
      if (a[i] == 0 && b[i] < 0) s = {1.0, -1.0};
      sets_.push_back(s);
    }
  }

  int NumBinaries() const { return static_cast<int>(sets_.size()); }

  Evaluation<double> Evaluate(const Node& node) const {
    Evaluation<double> e;
    const Interval kept = Kept(node);
    if (kept.Empty()) {
      e.status = BoundStatus::Infeasible;
      return e;
    }
    e.status = BoundStatus::Valid;
    e.lower_bound = CountState(node, Fix::One) + FreeDisjointFrom(node, kept, -1);
    const double x = 0.5 * (kept.lo + kept.hi);  // deliberately weak heuristic
    e.incumbent = Round(node, x);
    for (int i = 0; i < NumBinaries() && e.branch_var < 0; ++i) {
      if (node.state[i] == Fix::Free && sets_[i].Meets(kept) && !sets_[i].Contains(x)) {
        e.branch_var = i;
      }
    }
    if (propagate_) e.implied = Propagate(node, kept);
    return e;
  }

  /// f(z), or +inf when the kept constraints are inconsistent.
  double Objective(const std::vector<std::uint8_t>& z) const {
    Interval kept;
    int removed = 0;
    for (int i = 0; i < NumBinaries(); ++i) {
      if (z[i]) {
        ++removed;
      } else {
        kept = kept.Intersect(sets_[i]);
      }
    }
    return kept.Empty() ? kInfinity : removed;
  }

  double BruteForce() const {
    return MinOverAssignments(NumBinaries(), [this](const auto& z) { return Objective(z); });
  }
  const std::vector<Interval>& sets() const { return sets_; }

 protected:
  Interval Kept(const Node& node) const {
    Interval kept;
    for (int i = 0; i < NumBinaries(); ++i) {
      if (node.state[i] == Fix::Zero) kept = kept.Intersect(sets_[i]);
    }
    return kept;
  }

  int FreeDisjointFrom(const Node& node, const Interval& kept, int skip) const {
    int count = 0;
    for (int i = 0; i < NumBinaries(); ++i) {
      if (i != skip && node.state[i] == Fix::Free && !sets_[i].Meets(kept)) ++count;
    }
    return count;
  }

  Incumbent<double> Round(const Node& node, double x) const {
    Incumbent<double> inc;
    inc.model = x;
    inc.assignment.resize(sets_.size());
    int removed = 0;
    for (int i = 0; i < NumBinaries(); ++i) {
      const bool out = node.state[i] == Fix::One ||
                       (node.state[i] == Fix::Free && !sets_[i].Contains(x));
      inc.assignment[i] = out ? 1 : 0;
      removed += out ? 1 : 0;
    }
    inc.objective = removed;
    return inc;
  }

  /// Keeping i costs at least #One + #free disjoint from kept and I_i: fix i out when that
  /// reaches the cutoff (or when I_i misses the kept interval altogether).
  std::vector<Fixing> Propagate(const Node& node, const Interval& kept) const {
    std::vector<Fixing> out;
    const int ones = CountState(node, Fix::One);
    for (int i = 0; i < NumBinaries(); ++i) {
      if (node.state[i] != Fix::Free) continue;
      const Interval with_i = kept.Intersect(sets_[i]);
      if (with_i.Empty() || ones + FreeDisjointFrom(node, with_i, i) >= node.cutoff) {
        out.push_back({i, Fix::One});
      }
    }
    return out;
  }

 private:
  std::vector<Interval> sets_;  // {x in [-1, 1] : a_i x <= b_i}
  bool propagate_;
};

/// Adds root preprocessing: a constraint is removed when keeping it forces removing at least
/// `cutoff` others, or when it is unsatisfiable.
class MfsWithPreprocess : public MaxFeasibleSubsystem {
 public:
  explicit MfsWithPreprocess(MaxFeasibleSubsystem base) : MaxFeasibleSubsystem(std::move(base)) {}
  std::vector<Fixing> Preprocess(double cutoff) const {
    std::vector<Fixing> out;
    for (int i = 0; i < NumBinaries(); ++i) {
      int conflicts = 0;
      for (int j = 0; j < NumBinaries(); ++j) conflicts += j != i && !sets()[j].Meets(sets()[i]);
      if (sets()[i].Empty() || conflicts >= cutoff) out.push_back({i, Fix::One});
    }
    return out;
  }
};

/// Adds a cheap combinatorial bound: removed + unsatisfiable free constraints.
class MfsWithCombinatorial : public MaxFeasibleSubsystem {
 public:
  explicit MfsWithCombinatorial(MaxFeasibleSubsystem base)
      : MaxFeasibleSubsystem(std::move(base)) {}
  double CombinatorialBound(const Node& node) const {
    int count = 0;
    for (int i = 0; i < NumBinaries(); ++i) {
      count += node.state[i] == Fix::One || (node.state[i] == Fix::Free && sets()[i].Empty());
    }
    return count;
  }
};

class Knapsack {
 public:
  using Model = double;  // total weight of the chosen items

  static Knapsack Random(int n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> value(1.0, 10.0), weight(1.0, 10.0);
    std::vector<double> v(n), w(n);
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      v[i] = value(rng);
      w[i] = weight(rng);
      total += w[i];
    }
    return Knapsack(v, w, 0.4 * total);
  }

  Knapsack(std::vector<double> values, std::vector<double> weights, double capacity)
      : values_(std::move(values)), weights_(std::move(weights)), capacity_(capacity) {
    by_ratio_.resize(values_.size());
    std::iota(by_ratio_.begin(), by_ratio_.end(), 0);
    std::stable_sort(by_ratio_.begin(), by_ratio_.end(), [this](int a, int b) {
      return values_[a] / weights_[a] > values_[b] / weights_[b];
    });
  }

  int NumBinaries() const { return static_cast<int>(values_.size()); }

  /// Dantzig bound: fill by ratio, the first item that does not fit enters fractionally.
  Evaluation<double> Evaluate(const Node& node) const {
    Evaluation<double> e;
    double weight = 0.0, value = 0.0;
    for (int i = 0; i < NumBinaries(); ++i) {
      if (node.state[i] == Fix::One) weight += weights_[i], value += values_[i];
    }
    if (weight > capacity_) {
      e.status = BoundStatus::Infeasible;
      return e;
    }
    Incumbent<double> inc;
    inc.assignment.resize(values_.size());
    for (int i = 0; i < NumBinaries(); ++i) inc.assignment[i] = node.state[i] == Fix::One;
    double lp = value, greedy_w = weight, greedy_v = value, room = capacity_ - weight;
    for (int i : by_ratio_) {
      if (node.state[i] != Fix::Free) continue;
      if (weights_[i] <= room) {
        room -= weights_[i];
        lp += values_[i];
      } else if (e.branch_var < 0) {
        e.branch_var = i;  // the fractional item
        lp += values_[i] * room / weights_[i];
        room = 0.0;
      }
      if (greedy_w + weights_[i] <= capacity_) {
        greedy_w += weights_[i];
        greedy_v += values_[i];
        inc.assignment[i] = 1;
      }
    }
    e.status = BoundStatus::Valid;
    e.lower_bound = -lp;
    inc.objective = -greedy_v;
    inc.model = greedy_w;
    e.incumbent = inc;
    return e;
  }

  double Objective(const std::vector<std::uint8_t>& z) const {
    double w = 0.0, v = 0.0;
    for (int i = 0; i < NumBinaries(); ++i) {
      if (z[i]) w += weights_[i], v += values_[i];
    }
    return w > capacity_ ? kInfinity : -v;
  }

  double BruteForce() const {
    return MinOverAssignments(NumBinaries(), [this](const auto& z) { return Objective(z); });
  }

 private:
  std::vector<double> values_, weights_;
  double capacity_;
  std::vector<int> by_ratio_;  // items by decreasing value / weight
};

/// Checks the counter identities documented in stats.h.
template <class Model>
void ExpectCounterIdentities(const Report<Model>& r) {
  const Stats& s = r.stats;
  EXPECT_EQ(s.nodes_explored, s.nodes_pruned_by_bound + s.nodes_infeasible + s.nodes_resolved +
                                  s.nodes_branched + s.nodes_unresolved);
  EXPECT_EQ(s.nodes_created, s.nodes_explored + s.nodes_pruned_in_queue + r.open_nodes);
  EXPECT_EQ(s.retries + s.nodes_explored - s.nodes_pruned_by_combinatorial, s.evaluations);
  EXPECT_LE(s.failed_nodes_branched + s.failed_nodes_unresolved, s.failed_nodes);
  EXPECT_LE(s.numerical_failures, s.evaluations);
  if (!r.trace.empty()) {
    EXPECT_EQ(static_cast<std::int64_t>(r.trace.size()), s.nodes_explored);
  }
}

}  // namespace certigeo::bnb::toy
