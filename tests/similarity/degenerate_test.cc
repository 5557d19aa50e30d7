// Degenerate geometry, limits and large coordinates: each has a defined behaviour (see
// docs/similarity.md, "Degenerate input"), and none may produce a false certificate.
#include <chrono>
#include <random>

#include <gtest/gtest.h>

#include "problems/similarity/solve_similarity.h"
#include "tests/similarity/scene.h"

namespace certigeo::similarity {
namespace {

using testing::PlantedScene;
using testing::TestRng;

SolveOptions Serial() {
  SolveOptions o;
  o.num_threads = 1;
  return o;
}

// Whatever the status, the reported inliers are true inliers of the reported model and never
// exceed the proven bound.
void ExpectConsistent(const SimilarityData& d, const SolveResult& r) {
  ASSERT_LE(r.num_inliers, r.upper_bound);
  EXPECT_EQ(r.inliers, InlierSet(d, r.model));
}

TEST(SimilarityDegenerate, DuplicatedPairsCountOnceEach) {
  auto rng = TestRng();
  auto scene = PlantedScene(rng, 20, 0.5);
  const SolveResult before = SolveSimilarity(scene.data, Serial());
  ASSERT_EQ(before.status, "optimal");
  // Duplicate an inlier pair and an outlier pair: a match listed twice is two matches.
  scene.data.source.push_back(scene.data.source[scene.inliers[0]]);
  scene.data.target.push_back(scene.data.target[scene.inliers[0]]);
  scene.data.source.push_back(scene.data.source[19]);
  scene.data.target.push_back(scene.data.target[19]);
  const SolveResult after = SolveSimilarity(scene.data, Serial());
  ASSERT_EQ(after.status, "optimal");
  EXPECT_EQ(after.num_inliers, before.num_inliers + 1);
  ExpectConsistent(scene.data, after);
}

TEST(SimilarityDegenerate, CollinearInlierSetAmongGeneralOutliers) {
  // The consensus set is collinear (the rotation about the line is free): the maximum is still
  // well defined and certified; any rotation about the line is an optimal model.
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SimilarityModel truth = testing::RandomSimilarity(rng);
  SimilarityData d;
  d.epsilon = 0.05;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d p(0.2 * i, 0.1 * i, -0.05 * i);
    d.source.push_back(p);
    d.target.push_back(truth.Apply(p));
  }
  for (int i = 0; i < 8; ++i) {
    d.source.emplace_back(u(rng), u(rng), u(rng));
    d.target.push_back(truth.t + 30.0 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
  const SolveResult r = SolveSimilarity(d, Serial());
  ASSERT_EQ(r.status, "optimal") << r.message;
  EXPECT_GE(r.num_inliers, 10);
  ExpectConsistent(d, r);
}

TEST(SimilarityDegenerate, AllOutliersGivesAHonestSmallOptimum) {
  // No planted structure at all: the optimum is a small consensus, certified, with a model
  // that really has it.
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimilarityData d;
  d.epsilon = 0.01;
  for (int i = 0; i < 25; ++i) {
    d.source.emplace_back(u(rng), u(rng), u(rng));
    d.target.emplace_back(10 * u(rng), 10 * u(rng), 10 * u(rng));
  }
  const SolveResult r = SolveSimilarity(d, Serial());
  ASSERT_EQ(r.status, "optimal") << r.message;
  EXPECT_LE(r.num_inliers, 3);
  EXPECT_GE(r.num_inliers, 1);  // any single pair can be matched exactly
  ExpectConsistent(d, r);
}

TEST(SimilarityDegenerate, EcefSizedCoordinatesAreSolvedExactly) {
  // GPS in ECEF metres (~6.4e6) with a metre-level threshold: the answer must not depend on
  // where the origin is.
  auto rng = TestRng();
  auto scene = PlantedScene(rng, 30, 0.4);
  const SolveResult local = SolveSimilarity(scene.data, Serial());
  ASSERT_EQ(local.status, "optimal");
  const Eigen::Vector3d ecef(4.2e6, 1.1e6, 4.6e6);
  for (auto& v : scene.data.target) v += ecef;
  for (auto& w : scene.data.source) w += Eigen::Vector3d(1e5, -2e5, 3e5);
  const SolveResult far = SolveSimilarity(scene.data, Serial());
  ASSERT_EQ(far.status, "optimal") << far.message;
  EXPECT_EQ(far.inliers, local.inliers);
  ExpectConsistent(scene.data, far);
}

TEST(SimilarityLimits, TimeLimitIsKeptOnALargeProblem) {
  // 3000 pairs: the pairwise bound passes are O(N^2 log N) and the least squares on thousands
  // of inliers used to overrun the limit by seconds.
  auto rng = TestRng();
  auto scene = PlantedScene(rng, 3000, 0.2);
  SolveOptions o;
  o.time_limit_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveResult r = SolveSimilarity(scene.data, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(wall, 0.5 + 1.5) << r.status;  // generous margin: shared, noisy 2-core machines
  ASSERT_TRUE(r.status == "optimal" || r.status == "time_limit") << r.status;
  ExpectConsistent(scene.data, r);
  EXPECT_GE(r.num_inliers, static_cast<int>(scene.inliers.size()));
}

TEST(SimilarityLimits, TooManyPairsIsAClearError) {
  SimilarityData d;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < kMaxSimilarityPairs + 1; ++i) {
    d.source.emplace_back(u(rng), u(rng), u(rng));
    d.target.push_back(d.source.back());
  }
  const SolveResult r = SolveSimilarity(d, Serial());
  EXPECT_EQ(r.status, "invalid_input");
  EXPECT_NE(r.message.find("at most"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace certigeo::similarity
