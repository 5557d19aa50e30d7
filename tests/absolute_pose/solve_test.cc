// SolveAbsolutePose end to end: planted outliers, brute force on small problems, the rotation
// prior, baselines, thread independence, bad input, JSON.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/absolute_pose_json.h"
#include "problems/absolute_pose/leaf_decision.h"
#include "problems/absolute_pose/pose_geometry.h"

namespace certigeo::absolute_pose {
namespace {

SolveOptions Fast() {
  SolveOptions o;
  o.time_limit_s = 60.0;  // safety net only
  o.num_threads = 1;
  return o;
}

void ExpectCertified(const AbsolutePoseData& data, const SolveResult& r) {
  EXPECT_EQ(r.status, "optimal") << r.message;
  EXPECT_EQ(r.num_inliers, r.upper_bound);
  EXPECT_EQ(r.inliers, InlierSet(data, r.model));
  EXPECT_TRUE(InDomain(r.domain, r.model));
  for (int i : r.inliers) EXPECT_LE(r.errors_px[i], data.epsilon);
}

class Planted : public ::testing::TestWithParam<int> {};

TEST_P(Planted, RecoversThePlantedOutliers) {
  const SyntheticScene s = MakeSyntheticScene(20, 0.4, 0.5, 2.0, 200 + GetParam());
  const SolveResult r = SolveAbsolutePose(s.data, Fast());
  ExpectCertified(s.data, r);
  // Never fewer inliers than the planted pose has.
  EXPECT_GE(r.num_inliers, static_cast<int>(InlierSet(s.data, s.truth).size()));
  EXPECT_GE(r.num_inliers, r.ransac_inliers);
  EXPECT_TRUE(std::includes(r.inliers.begin(), r.inliers.end(), s.planted_inliers.begin(),
                            s.planted_inliers.end()));
}

INSTANTIATE_TEST_SUITE_P(Scenes, Planted, ::testing::Range(0, 3));

// Brute force on N = 9: every subset larger than the certified optimum is decided by the exact
// leaf decision, and none admits a pose ("optimal" never wrong); the certified set admits one.
TEST(AbsolutePoseBruteForce, NoLargerSubsetIsConsistent) {
  for (int seed = 0; seed < 2; ++seed) {
    const SyntheticScene s = MakeSyntheticScene(9, 0.35, 0.5, 2.0, 300 + seed);
    const SolveResult r = SolveAbsolutePose(s.data, Fast());
    ExpectCertified(s.data, r);
    const PoseGeometry geo(s.data, r.domain);
    PoseModel w;
    EXPECT_EQ(DecideInliers(s.data, geo, r.inliers, {}, 3000, &w), Decision::Feasible);
    const int n = s.data.size();
    int larger = 0, undecided = 0;
    for (int mask = 1; mask < (1 << n); ++mask) {
      std::vector<int> idx;
      for (int i = 0; i < n; ++i) {
        if (mask & (1 << i)) idx.push_back(i);
      }
      if (static_cast<int>(idx.size()) <= r.num_inliers) continue;
      const Decision d = DecideInliers(s.data, geo, idx, {}, 3000, &w);
      EXPECT_NE(d, Decision::Feasible) << "a larger consistent subset exists: seed " << seed;
      undecided += d == Decision::Undecided ? 1 : 0;
      ++larger;
    }
    EXPECT_GT(larger, 0);
    EXPECT_EQ(undecided, 0) << "seed " << seed;
  }
}

TEST(AbsolutePosePrior, NarrowPriorAroundTheTruthKeepsTheOptimum) {
  SyntheticScene s = MakeSyntheticScene(16, 0.4, 0.5, 2.0, 400);
  const SolveResult free_r = SolveAbsolutePose(s.data, Fast());
  ExpectCertified(s.data, free_r);
  s.data.prior_R = s.truth.R;
  s.data.max_rotation_deg = 5.0;
  const SolveResult r = SolveAbsolutePose(s.data, Fast());
  ExpectCertified(s.data, r);
  EXPECT_EQ(r.num_inliers, free_r.num_inliers);
  EXPECT_LE(RotationAngle(r.model.R, s.truth.R), 5.0 * M_PI / 180.0 + 1e-9);
}

TEST(AbsolutePosePrior, PriorAwayFromTheTruthIsRespected) {
  SyntheticScene s = MakeSyntheticScene(12, 0.3, 0.5, 2.0, 401);
  s.data.prior_R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() * s.truth.R;
  s.data.max_rotation_deg = 20.0;
  const SolveResult r = SolveAbsolutePose(s.data, Fast());
  if (r.status == "invalid_input") {
    // No RANSAC pose within the prior: reported, not a crash.
    EXPECT_FALSE(r.message.empty());
    return;
  }
  EXPECT_LE(RotationAngle(r.model.R, *s.data.prior_R), 20.0 * M_PI / 180.0 + 1e-9);
  EXPECT_LT(r.num_inliers, static_cast<int>(InlierSet(s.data, s.truth).size()));
}

TEST(AbsolutePoseBaselines, FaithfulAndNoLmiAgreeOnTheOptimum) {
  const SyntheticScene s = MakeSyntheticScene(12, 0.35, 0.5, 2.0, 500);
  const SolveResult def = SolveAbsolutePose(s.data, Fast());
  ExpectCertified(s.data, def);
  SolveOptions faithful = Fast();
  faithful.faithful = true;
  SolveOptions no_lmi = Fast();
  no_lmi.use_lmi = false;
  for (const SolveOptions& o : {faithful, no_lmi}) {
    const SolveResult r = SolveAbsolutePose(s.data, o);
    ExpectCertified(s.data, r);
    EXPECT_EQ(r.num_inliers, def.num_inliers);
  }
}

TEST(AbsolutePoseThreads, ResultDoesNotDependOnThreads) {
  const SyntheticScene s = MakeSyntheticScene(16, 0.4, 0.5, 2.0, 600);
  SolveOptions one = Fast(), two = Fast();
  two.num_threads = 2;
  one.time_limit_s = two.time_limit_s = 0.0;  // time limits make searches clock-dependent
  const SolveResult a = SolveAbsolutePose(s.data, one);
  const SolveResult b = SolveAbsolutePose(s.data, two);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.upper_bound, b.upper_bound);
}

TEST(AbsolutePoseBadInput, IsReportedNotSolved) {
  const SyntheticScene s = MakeSyntheticScene(10, 0.2, 0.5, 2.0, 700);
  auto expect_invalid = [](const AbsolutePoseData& d, const std::string& needle) {
    const SolveResult r = SolveAbsolutePose(d, Fast());
    EXPECT_EQ(r.status, "invalid_input");
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
  };
  AbsolutePoseData few = s.data;
  few.points.resize(3);
  few.pixels.resize(3);
  expect_invalid(few, "at least 4");
  AbsolutePoseData mismatch = s.data;
  mismatch.pixels.pop_back();
  expect_invalid(mismatch, "pixels has");
  AbsolutePoseData nan = s.data;
  nan.points[4].y() = std::nan("");
  expect_invalid(nan, "points[4]");
  AbsolutePoseData badk = s.data;
  badk.K(0, 0) = -5.0;
  expect_invalid(badk, "K must be");
  AbsolutePoseData eps = s.data;
  eps.epsilon = 0.0;
  expect_invalid(eps, "epsilon");
  AbsolutePoseData prior = s.data;
  prior.prior_R = 2.0 * Eigen::Matrix3d::Identity();
  expect_invalid(prior, "prior_R");
  // Every world point at one place: no hypothesis sees three matches in front of the camera.
  AbsolutePoseData same = s.data;
  for (auto& p : same.points) p = Eigen::Vector3d(1, 2, 3);
  expect_invalid(same, "behind the camera");
}

TEST(AbsolutePoseJson, RoundTripAndErrorsNameTheField) {
  SyntheticScene s = MakeSyntheticScene(8, 0.25, 0.5, 2.0, 800);
  s.data.camera_center_box = std::make_pair(Eigen::Vector3d(-20, -20, -20), Eigen::Vector3d(20, 20, 20));
  const nlohmann::json j = ProblemToJson(s.data);
  AbsolutePoseData back;
  std::string why;
  ASSERT_TRUE(ParseAbsolutePoseJson(j, &back, &why)) << why;
  EXPECT_EQ(back.points, s.data.points);
  EXPECT_EQ(back.pixels, s.data.pixels);
  EXPECT_EQ(back.K, s.data.K);
  ASSERT_TRUE(back.camera_center_box.has_value());
  auto fails_with = [](nlohmann::json bad, const std::string& needle) {
    AbsolutePoseData d;
    std::string w;
    EXPECT_FALSE(ParseAbsolutePoseJson(bad, &d, &w));
    EXPECT_NE(w.find(needle), std::string::npos) << w;
  };
  nlohmann::json bad = j;
  bad["points"][3] = {1, 2};
  fails_with(bad, "\"points\"[3]");
  bad = j;
  bad["pixels"][2] = "x";
  fails_with(bad, "\"pixels\"[2]");
  bad = j;
  bad["K"][1] = {0, 1};
  fails_with(bad, "\"K\"[1]");
  bad = j;
  bad.erase("epsilon");
  fails_with(bad, "epsilon");
  bad = j;
  bad["camera_center_box"] = {{0, 0, 0}};
  fails_with(bad, "camera_center_box");
  bad = j;
  bad["max_rotation_deg"] = 10;
  fails_with(bad, "prior_R");
  // The result object carries the documented fields, the domain among them.
  const SolveResult r = SolveAbsolutePose(s.data, Fast());
  const nlohmann::json out = ResultToJson(s.data, r);
  for (const char* key : {"status", "num_inliers", "inliers", "upper_bound", "num_points", "nodes",
                          "time_s", "model", "errors_px", "epsilon", "ransac_inliers",
                          "sdp_solves", "sdp_failures", "message", "domain"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_EQ(out["domain"]["radius"].get<double>(), r.domain.radius);
}

}  // namespace
}  // namespace certigeo::absolute_pose
