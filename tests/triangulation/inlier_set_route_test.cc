// auto's inlier-set route: TLS bounded by non-robust relaxations on the few inlier sets that
// could beat the candidate.  Checked against RTF (the route disabled) on real tracks where RT
// is not tight, and on coplanar-centre scenes with and without an outlier.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "problems/triangulation/geometry.h"
#include "problems/triangulation/triangulation.h"
#include "problems/triangulation/triangulation_json.h"
#include "tests/triangulation/scene_util.h"

namespace certigeo::triangulation {
namespace {

TriangulationProblem LoadTrack(const std::string& name) {
  std::ifstream in(std::string(CERTIGEO_SOURCE_DIR) + "/tests/data/triangulation/" + name);
  EXPECT_TRUE(in.good()) << name;
  TriangulationProblem p;
  std::string why;
  EXPECT_TRUE(ParseTriangulationJson(nlohmann::json::parse(in), &p, &why)) << why;
  return p;
}

TriangulationResult SolveAuto(TriangulationProblem p, int max_inlier_sets) {
  p.relaxation = Relaxation::Auto;
  SolveOptions o;
  o.max_inlier_sets = max_inlier_sets;
  return Triangulate(p, o);
}

double Tol(double cost) { return 1e-5 * std::max(cost, 1.0); }

// Two results of one problem: each bound is valid, so neither may exceed the other's cost, and
// two certified answers must have the same cost.
void ExpectConsistent(const TriangulationResult& a, const TriangulationResult& b,
                      const std::string& what) {
  EXPECT_LE(a.lower_bound, b.cost + Tol(b.cost)) << what;
  EXPECT_LE(b.lower_bound, a.cost + Tol(a.cost)) << what;
  if (a.certified && b.certified) {
    EXPECT_NEAR(a.cost, b.cost, 2 * Tol(a.cost)) << what;
  }
}

TEST(InlierSetRoute, RealThreeViewTracksWhereRtIsNotTight) {
  for (const std::string name : {"kapture_point_636.json", "kapture_point_32.json"}) {
    const TriangulationProblem p = LoadTrack(name);
    TriangulationProblem rt = p;
    rt.relaxation = Relaxation::RT;
    const TriangulationResult rt_only = Triangulate(rt, SolveOptions{});
    EXPECT_FALSE(rt_only.certified) << name << ": the case this route exists for";

    const TriangulationResult route = SolveAuto(p, 64);
    ASSERT_TRUE(route.certified) << name << ": " << route.message;
    EXPECT_EQ(route.relaxation_used, Relaxation::T) << route.message;
    EXPECT_EQ(route.inliers.size(), 3u);
    EXPECT_NEAR(route.cost, TlsCost(p, route.point), 1e-9 * std::max(route.cost, 1.0));
    EXPECT_LE(route.cost, 100.0);  // below the smallest truncation (10 px)
    EXPECT_LT(route.time_s, 0.5);

    const TriangulationResult rtf = SolveAuto(p, 0);  // route off: RT, then RTF
    EXPECT_EQ(rtf.relaxation_used, Relaxation::RTF);
    ExpectConsistent(route, rtf, name);
  }
}

// Centres on a circle in z = 0 and the point near that plane (street-level rigs): RT is often
// not tight.  With one gross outlier the route enumerates the n single-outlier sets.
TEST(InlierSetRoute, CoplanarCentresWithAndWithoutAnOutlier) {
  int certified_by_route = 0, with_outlier = 0, both = 0;
  for (unsigned seed = 0; seed < 3; ++seed) {
    for (int outlier = 0; outlier < 2; ++outlier) {
      Eigen::Vector3d truth;
      TriangulationProblem p = testing::CoplanarScene(5, 2.0, seed, &truth);
      p.threshold_px.assign(5, 20.0);
      if (outlier) p.observations[seed % 5] += Eigen::Vector2d(300.0, -150.0);
      const TriangulationResult route = SolveAuto(p, 64);
      const TriangulationResult rtf = SolveAuto(p, 0);
      const std::string what = "seed " + std::to_string(seed) + " outlier " +
                               std::to_string(outlier) + ": " + route.message + " | " +
                               rtf.message;
      ExpectConsistent(route, rtf, what);
      both += route.certified && rtf.certified;
      if (route.certified) {
        EXPECT_NEAR(route.cost, route.lower_bound, Tol(route.cost)) << what;
        EXPECT_EQ(static_cast<int>(route.inliers.size()), 5 - outlier) << what;
      }
      if (route.certified && route.relaxation_used != Relaxation::RT &&
          route.relaxation_used != Relaxation::RTF) {
        ++certified_by_route;
        with_outlier += outlier;
      }
    }
  }
  std::printf("coplanar scenes: %d certified by the route (%d with an outlier), %d also by RTF\n",
              certified_by_route, with_outlier, both);
  // The route must actually carry some of these (else this test checks nothing of it).
  EXPECT_GE(certified_by_route, 3);
  EXPECT_GE(with_outlier, 1);
  EXPECT_GE(both, 2);  // and the RTF reference must certify some, so costs are compared
}

TEST(InlierSetRoute, DisabledByZeroAndSkippedWhenTooManySetsAreNeeded) {
  const TriangulationProblem p = LoadTrack("kapture_point_636.json");
  const TriangulationResult off = SolveAuto(p, 0);
  EXPECT_NE(off.relaxation_used, Relaxation::T);
  // A 0.5 px truncation: the candidate has an outlier view (its errors reach ~1 px), so the
  // route needs at least 1 + 3 outlier sets; with a cap of 1 it is skipped and RT/RTF decide.
  TriangulationProblem tight = p;
  tight.threshold_px.assign(3, 0.5);
  const TriangulationResult skipped = SolveAuto(tight, 1);
  EXPECT_NE(skipped.relaxation_used, Relaxation::T) << skipped.message;
  const TriangulationResult reference = SolveAuto(tight, 0);
  ExpectConsistent(skipped, reference, "0.5 px");
}

}  // namespace
}  // namespace certigeo::triangulation

namespace certigeo::triangulation {
namespace {

// Real outlier-heavy tracks (8-11 views, 2-5 outliers): the route certifies them, and no
// inlier set's own least-squares optimum (each of the 2^n - n - 1 sets, solved with T) has a
// lower TLS cost than the certified one, nor than its bound.
TEST(InlierSetRoute, OutlierHeavyRealTracksAgainstEveryInlierSet) {
  for (const std::string name : {"fountain_point_1596.json", "fountain_point_1811.json",
                                 "fountain_point_702.json", "fountain_point_28.json"}) {
    const TriangulationProblem p = LoadTrack(name);
    const TriangulationResult route = SolveAuto(p, 4096);
    ASSERT_TRUE(route.certified) << name << ": " << route.message;
    EXPECT_NE(route.message.find("inlier-set route"), std::string::npos) << route.message;
    EXPECT_LT(route.time_s, 2.0) << name;
    const int n = p.size();
    double best_other = std::numeric_limits<double>::infinity();
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      if (__builtin_popcount(mask) < 2) continue;
      std::vector<int> views;
      for (int i = 0; i < n; ++i) {
        if (mask >> i & 1u) views.push_back(i);
      }
      const TriangulationResult r =
          Triangulate(internal::ViewSubset(p, views, Relaxation::T), SolveOptions{});
      if (r.status == "invalid_input") continue;
      best_other = std::min(best_other, TlsCost(p, r.point));
    }
    EXPECT_LE(route.cost, best_other + Tol(route.cost)) << name;
    EXPECT_LE(route.lower_bound, best_other + Tol(best_other)) << name;
  }
}

}  // namespace
}  // namespace certigeo::triangulation
