// SolveAbsolutePose honours its time limit in every phase (RANSAC, preprocessing anchor proofs,
// node bounds, leaf decisions, final refinement): a run over the limit returns within
// max(1 s, 5%) of it, with a consistent, uncertified result (incumbent + proven bound).
#include <chrono>

#include <gtest/gtest.h>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {
namespace {

double TimedSolve(const AbsolutePoseData& data, const SolveOptions& o, SolveResult* r) {
  const auto t0 = std::chrono::steady_clock::now();
  *r = SolveAbsolutePose(data, o);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ExpectConsistent(const AbsolutePoseData& data, const SolveResult& r) {
  EXPECT_EQ(r.inliers, InlierSet(data, r.model));
  EXPECT_EQ(r.num_inliers, static_cast<int>(r.inliers.size()));
  EXPECT_LE(r.num_inliers, r.upper_bound);
  EXPECT_LE(r.upper_bound, data.size());
}

struct LimitCase {
  int n;
  double outliers;
  double limit_s;
  int threads;
};

class TimeLimit : public ::testing::TestWithParam<LimitCase> {};

// Hundreds of matches at 50-85% outliers: far from certifiable within the limit, and each
// anchor bound costs O(n^2 log n), so a phase that reads the clock too rarely overruns.
TEST_P(TimeLimit, StopsWithinTheMargin) {
  const LimitCase c = GetParam();
  const SyntheticScene s = MakeSyntheticScene(c.n, c.outliers, 0.5, 2.0, 41);
  SolveOptions o;
  o.time_limit_s = c.limit_s;
  o.num_threads = c.threads;
  SolveResult r;
  const double wall = TimedSolve(s.data, o, &r);
  const double margin = std::max(1.0, 0.05 * c.limit_s);
  EXPECT_LT(wall, c.limit_s + margin) << "status " << r.status << ", reported " << r.time_s;
  EXPECT_EQ(r.status, "time_limit") << r.message;  // the instance is hard: not certified
  ExpectConsistent(s.data, r);
  if (r.ransac_inliers >= 3) {
    EXPECT_GE(r.num_inliers, r.ransac_inliers);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, TimeLimit,
                         ::testing::Values(LimitCase{400, 0.5, 1.0, 1},
                                           LimitCase{400, 0.5, 1.0, 2},
                                           LimitCase{600, 0.85, 0.5, 1}));

}  // namespace
}  // namespace certigeo::absolute_pose
