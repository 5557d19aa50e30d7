// The exhaustive MLESAC baseline: finds the planted point among outliers, is never certified, and
// its cost is never below a certified lower bound of the relaxation.
#include <gtest/gtest.h>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation {
namespace {

TEST(Mlesac, FindsThePlantedPointAmongOutliers) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SyntheticTrack s = MakeSyntheticTrack(7, 3, 1.0, seed);
    // At the paper's 200 px a uniform outlier lands within the threshold ~5% of the time; at
    // 20 px (1 px noise) the planted inlier set is the TLS optimum but for ~0.05% of draws.
    s.problem.threshold_px.assign(7, 20.0);
    const TriangulationResult r = TriangulateMlesac(s.problem, SolveOptions());
    ASSERT_EQ(r.status, "heuristic") << r.message;
    EXPECT_FALSE(r.certified);
    EXPECT_EQ(r.inliers, s.planted_inliers) << "seed " << seed;
    // 1 px of noise at ~2 units and f ~ 1000 px: a few thousandths of a unit.
    EXPECT_LT((r.point - s.truth).norm(), 0.02) << "seed " << seed;
    EXPECT_DOUBLE_EQ(r.cost, TlsCost(s.problem, r.point));
    EXPECT_EQ(r.lower_bound, 0.0);
    ASSERT_EQ(r.errors_px.size(), 7u);
  }
}

TEST(Mlesac, NeverBelowACertifiedBound) {
  int certified = 0;
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    SyntheticTrack s = MakeSyntheticTrack(5, static_cast<int>(seed % 4), 20.0, seed);
    const TriangulationResult m = TriangulateMlesac(s.problem, SolveOptions());
    s.problem.relaxation = Relaxation::RT;  // fast; RT is tight on most of these
    const TriangulationResult r = Triangulate(s.problem, SolveOptions());
    if (!r.certified) continue;
    ++certified;
    EXPECT_GE(m.cost, r.lower_bound - 1e-6 * std::max(1.0, m.cost)) << "seed " << seed;
    EXPECT_GE(m.cost, r.cost - 1e-6 * std::max(1.0, m.cost)) << "seed " << seed;
  }
  EXPECT_GT(certified, 20);  // the comparison must not be vacuous
}

TEST(Mlesac, RejectsInvalidInput) {
  SyntheticTrack s = MakeSyntheticTrack(3, 0, 1.0, 1);
  s.problem.cameras.pop_back();  // lengths differ
  const TriangulationResult r = TriangulateMlesac(s.problem, SolveOptions());
  EXPECT_EQ(r.status, "invalid_input");
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace certigeo::triangulation
