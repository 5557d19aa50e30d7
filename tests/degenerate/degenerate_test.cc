// Degenerate geometry across every problem kind, through the one public entry point
// api::SolveProblem (docs/degenerate.md).  Each TEST is one kind x one case and asserts the
// defined behaviour: BadInput with a clear message, or a solve whose claim is re-checked here
// with code of this file (own projection, own inlier criteria, own witness models), never with
// the solver's helpers.  Nothing may crash, hang (time_limit_s guards every solve), emit a
// non-finite number or certify falsely.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/solve_problem.h"

namespace certigeo {
namespace {

using nlohmann::json;
using api::Outcome;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// ---- JSON and solve helpers -----------------------------------------------------------------

json Mat(const Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}
json Vec(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json Px(const Vector2d& v) { return {v.x(), v.y()}; }

Matrix3d ReadMat(const json& j) {
  Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}
Vector3d ReadVec(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
std::vector<int> ReadInts(const json& j) {
  std::vector<int> v;
  for (const auto& e : j) v.push_back(e.get<int>());
  return v;
}

// True when any number anywhere in `j` is NaN or infinite (a JSON writer would print null).
bool HasNonFinite(const json& j) {
  if (j.is_number_float()) return !std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object()) {
    for (const auto& e : j) {
      if (HasNonFinite(e)) return true;
    }
  }
  return false;
}

// Every solve is guarded by a time limit so that nothing can hang; each test stays below 5 s
// in Release.  Sanitized builds run ~5x slower, and a solve cut by the limit is (correctly) not
// certified, so the guard scales with the build.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kLimitS = 20.0;
#else
constexpr double kLimitS = 4.0;
#endif

struct Solved {
  api::SolveResponse r;
  double wall_s = 0.0;
};

Solved SolveJson(const json& problem) {
  api::SolveRequest request;
  request.time_limit_s = kLimitS;
  request.threads = 1;
  request.seed = 7;
  const auto t0 = std::chrono::steady_clock::now();
  Solved s;
  s.r = api::SolveProblem(problem, request);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // What each case ended with, for the docs table (visible with --gtest_output=xml).
  std::string what = api::ToString(s.r.outcome);
  what += " ";
  what += s.r.result.is_object() ? s.r.result.value("status", "") : "";
  what += " ";
  what += std::to_string(s.wall_s);
  if (s.r.result.is_object() && s.r.result.contains("point")) {
    what += " cost ";
    what += s.r.result["cost"].dump();
    what += " point ";
    what += s.r.result["point"].dump();
  }
  ::testing::Test::RecordProperty("outcome", what);
  // Never a hang (a generous margin over the limit for a shared machine), never NaN.
  EXPECT_LT(s.wall_s, kLimitS + 3.0);
  EXPECT_FALSE(HasNonFinite(s.r.result)) << s.r.result.dump();
  return s;
}

void ExpectBadInput(const Solved& s, const std::string& words) {
  EXPECT_EQ(s.r.outcome, Outcome::BadInput) << s.r.result.dump();
  EXPECT_NE(s.r.error.find(words), std::string::npos) << "message: " << s.r.error;
}

// The consensus claim: the reported inliers are exactly what our own criterion says of the
// reported model, never more than the proven bound, and "certified" means bound == count.
void ExpectConsensusClaim(const Solved& s, const std::vector<int>& recomputed) {
  ASSERT_NE(s.r.outcome, Outcome::BadInput) << s.r.error;
  const json& j = s.r.result;
  const std::vector<int> inliers = ReadInts(j.at("inliers"));
  EXPECT_EQ(inliers, recomputed);
  EXPECT_EQ(j.at("num_inliers").get<int>(), static_cast<int>(inliers.size()));
  EXPECT_LE(j.at("num_inliers").get<int>(), j.at("upper_bound").get<int>());
  if (s.r.outcome == Outcome::Certified) {
    EXPECT_EQ(j.at("status"), "optimal");
    EXPECT_EQ(j.at("upper_bound").get<int>(), j.at("num_inliers").get<int>());
  } else {
    EXPECT_NE(j.at("status"), "optimal");
  }
}

Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(Eigen::Vector4d(g(rng), g(rng), g(rng), g(rng)).normalized())
      .toRotationMatrix();
}

Matrix3d Intrinsics() {
  Matrix3d K;
  K << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  return K;
}

// World-to-camera rotation of a camera at `c` looking at `target`.
Matrix3d LookAt(const Vector3d& c, const Vector3d& target) {
  const Vector3d z = (target - c).normalized();
  Vector3d up(0, 0, 1);
  if (std::abs(z.dot(up)) > 0.9) up = Vector3d(0, 1, 0);
  const Vector3d x = up.cross(z).normalized();
  Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = z.cross(x).transpose();
  R.row(2) = z.transpose();
  return R;
}

// Our own pinhole projection (x_cam = R X + t); false when the depth is not positive.
bool Project(const Matrix3d& K, const Matrix3d& R, const Vector3d& t, const Vector3d& X,
             Vector2d* px) {
  const Vector3d p = K * (R * X + t);
  if (!(p.z() > 0.0)) return false;  // K's last row is (0, 0, 1): p.z() is the depth
  *px = p.head<2>() / p.z();
  return true;
}

// ---- similarity -----------------------------------------------------------------------------

struct Sim {
  double s = 1.0;
  Matrix3d R = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
};

json SimilarityProblem(const std::vector<Vector3d>& src, const std::vector<Vector3d>& dst,
                       double eps) {
  json j = {{"kind", "similarity"}, {"epsilon", eps}};
  j["source"] = json::array();
  j["target"] = json::array();
  for (const auto& p : src) j["source"].push_back(Vec(p));
  for (const auto& q : dst) j["target"].push_back(Vec(q));
  return j;
}

std::vector<int> SimInliers(const json& pb, const Sim& m) {
  std::vector<int> in;
  const double eps = pb["epsilon"].get<double>();
  for (size_t i = 0; i < pb["source"].size(); ++i) {
    const Vector3d p = ReadVec(pb["source"][i]), q = ReadVec(pb["target"][i]);
    if ((m.s * m.R * p + m.t - q).norm() <= eps) in.push_back(static_cast<int>(i));
  }
  return in;
}

Sim SimModel(const json& result) {
  Sim m;
  m.s = result.at("model").at("scale").get<double>();
  m.R = ReadMat(result.at("model").at("R"));
  m.t = ReadVec(result.at("model").at("t"));
  return m;
}

// Witnesses: a closed-form fit (our own Umeyama with the default scale range [0.2, 5]) on
// every triple.  None may have more inliers than the proven bound.
int BestTripleWitness(const json& pb) {
  const int n = static_cast<int>(pb["source"].size());
  int best = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        Eigen::Matrix3d src, dst;
        for (int k = 0; k < 3; ++k) {
          const int i = k == 0 ? a : (k == 1 ? b : c);
          src.col(k) = ReadVec(pb["source"][i]);
          dst.col(k) = ReadVec(pb["target"][i]);
        }
        const Vector3d ms = src.rowwise().mean(), md = dst.rowwise().mean();
        const Matrix3d cs = src.colwise() - ms, cd = dst.colwise() - md;
        Eigen::JacobiSVD<Matrix3d> svd(cd * cs.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
        Matrix3d D = Matrix3d::Identity();
        if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
        Sim m;
        m.R = svd.matrixU() * D * svd.matrixV().transpose();
        const double var = cs.squaredNorm();
        if (!(var > 1e-12)) continue;
        m.s = std::clamp((svd.singularValues().asDiagonal() * D).trace() / var, 0.2, 5.0);
        m.t = md - m.s * m.R * ms;
        best = std::max(best, static_cast<int>(SimInliers(pb, m).size()));
      }
  return best;
}

struct SimScene {
  std::vector<Vector3d> src, dst;
  Sim truth;
};

// `n_in` pairs exactly related by a random similarity (scale 2), then `n_out` random pairs.
SimScene PlantedSimilarity(std::mt19937_64& rng, const std::vector<Vector3d>& inlier_src,
                           int n_out) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimScene sc;
  sc.truth.s = 2.0;
  sc.truth.R = RandomRotation(rng);
  sc.truth.t = Vector3d(1, -2, 3);
  for (const auto& p : inlier_src) {
    sc.src.push_back(p);
    sc.dst.push_back(sc.truth.s * sc.truth.R * p + sc.truth.t);
  }
  for (int i = 0; i < n_out; ++i) {
    sc.src.emplace_back(u(rng), u(rng), u(rng));
    sc.dst.push_back(sc.truth.t + 20.0 * Vector3d(u(rng), u(rng), u(rng)));
  }
  return sc;
}

TEST(DegenerateSimilarity, CollinearSourcesAreBadInput) {
  std::vector<Vector3d> src, dst;
  for (int i = 0; i < 8; ++i) {
    src.emplace_back(0.3 * i, -0.1 * i, 0.2 * i);
    dst.emplace_back(0.6 * i, -0.2 * i + 1.0, 0.4 * i);
  }
  ExpectBadInput(SolveJson(SimilarityProblem(src, dst, 0.05)), "collinear");
}

TEST(DegenerateSimilarity, CoincidentSourcesAreBadInput) {
  std::vector<Vector3d> src(6, Vector3d(1, 2, 3)), dst;
  for (int i = 0; i < 6; ++i) dst.emplace_back(i, 0, 0);
  ExpectBadInput(SolveJson(SimilarityProblem(src, dst, 0.05)), "coincident");
}

TEST(DegenerateSimilarity, CoincidentTargetsGiveATrueOptimum) {
  // Every target is one point: a valid problem (the scale is bounded below by 0.2), whose
  // optimum is the largest set of sources within eps / 0.2 of a common centre.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> src, dst(12, Vector3d(5, 5, 5));
  for (int i = 0; i < 4; ++i) src.push_back(Vector3d(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)));
  for (int i = 0; i < 8; ++i) src.push_back(Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng)));
  const json pb = SimilarityProblem(src, dst, 0.02);
  const Solved s = SolveJson(pb);
  ExpectConsensusClaim(s, SimInliers(pb, SimModel(s.r.result)));
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_GE(s.r.result["num_inliers"].get<int>(), 4);  // the tight cluster is a witness
  EXPECT_LE(BestTripleWitness(pb), s.r.result["upper_bound"].get<int>());
}

TEST(DegenerateSimilarity, PlanarSourcesAreCertified) {
  // Coplanar (not collinear) sources determine the rotation: an ordinary certified solve.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> plane;
  for (int i = 0; i < 10; ++i) plane.emplace_back(u(rng), u(rng), 0.0);
  const SimScene sc = PlantedSimilarity(rng, plane, 5);
  const json pb = SimilarityProblem(sc.src, sc.dst, 0.05);
  const Solved s = SolveJson(pb);
  ExpectConsensusClaim(s, SimInliers(pb, SimModel(s.r.result)));
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_GE(s.r.result["num_inliers"].get<int>(), static_cast<int>(SimInliers(pb, sc.truth).size()));
  EXPECT_LE(BestTripleWitness(pb), s.r.result["upper_bound"].get<int>());
}

TEST(DegenerateSimilarity, AllOutliersGiveASmallTrueOptimum) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> src, dst;
  for (int i = 0; i < 14; ++i) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.emplace_back(10 * u(rng), 10 * u(rng), 10 * u(rng));
  }
  const json pb = SimilarityProblem(src, dst, 0.01);
  const Solved s = SolveJson(pb);
  ExpectConsensusClaim(s, SimInliers(pb, SimModel(s.r.result)));
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  const int k = s.r.result["num_inliers"].get<int>();
  EXPECT_GE(k, 1);
  EXPECT_LE(k, 3);
  EXPECT_LE(BestTripleWitness(pb), s.r.result["upper_bound"].get<int>());
}

TEST(DegenerateSimilarity, DuplicatePairsCountTwice) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> cloud;
  for (int i = 0; i < 8; ++i) cloud.emplace_back(u(rng), u(rng), u(rng));
  SimScene sc = PlantedSimilarity(rng, cloud, 4);
  const json once = SimilarityProblem(sc.src, sc.dst, 0.05);
  // Two inlier pairs and one outlier pair listed twice.
  for (int i : {0, 3, 9}) {
    sc.src.push_back(sc.src[i]);
    sc.dst.push_back(sc.dst[i]);
  }
  const json twice = SimilarityProblem(sc.src, sc.dst, 0.05);
  const Solved a = SolveJson(once), b = SolveJson(twice);
  ExpectConsensusClaim(a, SimInliers(once, SimModel(a.r.result)));
  ExpectConsensusClaim(b, SimInliers(twice, SimModel(b.r.result)));
  ASSERT_EQ(a.r.outcome, Outcome::Certified);
  ASSERT_EQ(b.r.outcome, Outcome::Certified);
  EXPECT_EQ(b.r.result["num_inliers"].get<int>(), a.r.result["num_inliers"].get<int>() + 2);
}

TEST(DegenerateSimilarity, AllPairsIdenticalAreBadInput) {
  // One pair repeated: coincident sources.
  const std::vector<Vector3d> src(5, Vector3d(1, 0, 0)), dst(5, Vector3d(0, 1, 0));
  ExpectBadInput(SolveJson(SimilarityProblem(src, dst, 0.05)), "collinear");
}

// ---- absolute pose --------------------------------------------------------------------------

struct Pose {
  Matrix3d R = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
};

json AbsoluteProblem(const std::vector<Vector3d>& X, const std::vector<Vector2d>& x, double eps) {
  json j = {{"kind", "absolute_pose"}, {"K", Mat(Intrinsics())}, {"epsilon", eps}};
  j["points"] = json::array();
  j["pixels"] = json::array();
  for (const auto& p : X) j["points"].push_back(Vec(p));
  for (const auto& p : x) j["pixels"].push_back(Px(p));
  return j;
}

std::vector<int> PoseInliers(const json& pb, const Pose& m) {
  std::vector<int> in;
  const double eps = pb["epsilon"].get<double>();
  for (size_t i = 0; i < pb["points"].size(); ++i) {
    Vector2d px;
    const Vector2d obs(pb["pixels"][i][0].get<double>(), pb["pixels"][i][1].get<double>());
    if (Project(Intrinsics(), m.R, m.t, ReadVec(pb["points"][i]), &px) && (px - obs).norm() <= eps) {
      in.push_back(static_cast<int>(i));
    }
  }
  return in;
}

Pose PoseFromResult(const json& result) {
  Pose m;
  m.R = ReadMat(result.at("model").at("R"));
  m.t = ReadVec(result.at("model").at("t"));
  return m;
}

// A camera at `centre` looking at `target`.
Pose PoseAt(const Vector3d& centre, const Vector3d& target) {
  Pose p;
  p.R = LookAt(centre, target);
  p.t = -p.R * centre;
  return p;
}

std::vector<Vector2d> Observe(const Pose& pose, const std::vector<Vector3d>& X,
                              std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<Vector2d> x;
  for (const auto& p : X) {
    Vector2d px;
    EXPECT_TRUE(Project(Intrinsics(), pose.R, pose.t, p, &px));
    x.push_back(px + Vector2d(g(rng), g(rng)));
  }
  return x;
}

void AppendRandomMatches(std::mt19937_64& rng, int n, std::vector<Vector3d>* X,
                         std::vector<Vector2d>* x) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), px(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    X->emplace_back(u(rng), u(rng), u(rng));
    x->emplace_back(640 * px(rng), 480 * px(rng));
  }
}

// The reported pose really has its inliers, and the planted pose never beats the bound.
void ExpectPoseClaim(const json& pb, const Solved& s, const Pose* truth) {
  ExpectConsensusClaim(s, PoseInliers(pb, PoseFromResult(s.r.result)));
  if (truth) {
    EXPECT_LE(static_cast<int>(PoseInliers(pb, *truth).size()), s.r.result["upper_bound"].get<int>());
  }
}

TEST(DegenerateAbsolutePose, CollinearPointsAmongOutliers) {
  // The inliers lie on one line (the rotation about it is free): the maximum consensus is
  // still defined; a certificate must hold against the planted pose.
  std::mt19937_64 rng(21);
  std::vector<Vector3d> X;
  for (int i = 0; i < 8; ++i) X.emplace_back(-1.0 + 0.25 * i, 0.1 * i, 0.05 * i);
  const Pose truth = PoseAt(Vector3d(0.5, -1, -6), Vector3d(0, 0.35, 0.2));
  std::vector<Vector2d> x = Observe(truth, X, rng, 0.2);
  AppendRandomMatches(rng, 3, &X, &x);
  const json pb = AbsoluteProblem(X, x, 2.0);
  const Solved s = SolveJson(pb);
  if (s.r.outcome == Outcome::BadInput) {
    EXPECT_NE(s.r.error.find("degenerate"), std::string::npos) << s.r.error;
    return;
  }
  ExpectPoseClaim(pb, s, &truth);
}

TEST(DegenerateAbsolutePose, CoincidentPoints) {
  // Every world point is the same point: any pose that sees it at the pixel explains every
  // match, so the trivial bound N is reached; or the P3P hypotheses are rejected as degenerate.
  std::mt19937_64 rng(22);
  const std::vector<Vector3d> X(6, Vector3d(0.2, 0.1, 0.3));
  const Pose truth = PoseAt(Vector3d(0, 0, -5), Vector3d::Zero());
  const std::vector<Vector2d> x = Observe(truth, X, rng, 0.0);
  const json pb = AbsoluteProblem(X, x, 2.0);
  const Solved s = SolveJson(pb);
  if (s.r.outcome == Outcome::BadInput) {
    EXPECT_NE(s.r.error.find("degenerate"), std::string::npos) << s.r.error;
    return;
  }
  ExpectPoseClaim(pb, s, &truth);
}

TEST(DegenerateAbsolutePose, PlanarSceneIsCertified) {
  // All points on one plane: the ordinary PnP case, well determined.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> X;
  for (int i = 0; i < 10; ++i) X.emplace_back(u(rng), u(rng), 0.0);
  const Pose truth = PoseAt(Vector3d(0.4, -0.3, -5), Vector3d(0, 0, 0));
  std::vector<Vector2d> x = Observe(truth, X, rng, 0.3);
  AppendRandomMatches(rng, 4, &X, &x);
  const json pb = AbsoluteProblem(X, x, 2.0);
  const Solved s = SolveJson(pb);
  ExpectPoseClaim(pb, s, &truth);
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_GE(s.r.result["num_inliers"].get<int>(), 10);
}

TEST(DegenerateAbsolutePose, VeryDistantPoints) {
  // Points 2000 units away, spread over 100 units: the translation is poorly conditioned but
  // the criterion is not; no NaN, and any certificate holds against the planted pose.
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> X;
  for (int i = 0; i < 10; ++i) X.emplace_back(100 * u(rng), 80 * u(rng), 2000 + 50 * u(rng));
  const Pose truth = PoseAt(Vector3d(1, 2, 0), Vector3d(0, 0, 2000));
  std::vector<Vector2d> x = Observe(truth, X, rng, 0.3);
  std::uniform_real_distribution<double> px(0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    X.emplace_back(100 * u(rng), 80 * u(rng), 2000 + 50 * u(rng));
    x.emplace_back(640 * px(rng), 480 * px(rng));
  }
  const json pb = AbsoluteProblem(X, x, 2.0);
  const Solved s = SolveJson(pb);
  ExpectPoseClaim(pb, s, &truth);
  EXPECT_GE(s.r.result["num_inliers"].get<int>(), 10);
}

TEST(DegenerateAbsolutePose, AllOutliersGiveAHonestSmallOptimum) {
  std::mt19937_64 rng(25);
  std::vector<Vector3d> X;
  std::vector<Vector2d> x;
  AppendRandomMatches(rng, 10, &X, &x);
  const json pb = AbsoluteProblem(X, x, 1.0);
  const Solved s = SolveJson(pb);
  if (s.r.outcome == Outcome::BadInput) {
    EXPECT_NE(s.r.error.find("RANSAC"), std::string::npos) << s.r.error;
    return;
  }
  ExpectPoseClaim(pb, s, nullptr);
  EXPECT_LE(s.r.result["num_inliers"].get<int>(), 5);
  // Witnesses: poses looking at each point from many centres; none beats the bound.
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int best = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vector3d c = 6.0 * Vector3d(u(rng), u(rng), u(rng));
    best = std::max(best, static_cast<int>(PoseInliers(pb, PoseAt(c, X[k % X.size()])).size()));
  }
  EXPECT_LE(best, s.r.result["upper_bound"].get<int>());
}

TEST(DegenerateAbsolutePose, DuplicateMatchesCountTwice) {
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> X;
  for (int i = 0; i < 8; ++i) X.emplace_back(u(rng), u(rng), u(rng));
  const Pose truth = PoseAt(Vector3d(0.3, 0.2, -6), Vector3d::Zero());
  std::vector<Vector2d> x = Observe(truth, X, rng, 0.3);
  AppendRandomMatches(rng, 3, &X, &x);
  const json once = AbsoluteProblem(X, x, 2.0);
  for (int i : {1, 4, 9}) {
    X.push_back(X[i]);
    x.push_back(x[i]);
  }
  const json twice = AbsoluteProblem(X, x, 2.0);
  const Solved a = SolveJson(once), b = SolveJson(twice);
  ExpectPoseClaim(once, a, &truth);
  ExpectPoseClaim(twice, b, &truth);
  ASSERT_EQ(a.r.outcome, Outcome::Certified) << a.r.result.dump();
  ASSERT_EQ(b.r.outcome, Outcome::Certified) << b.r.result.dump();
  EXPECT_EQ(b.r.result["num_inliers"].get<int>(), a.r.result["num_inliers"].get<int>() + 2);
}

// ---- relative pose --------------------------------------------------------------------------

json RelativeProblem(const std::vector<Vector2d>& p1, const std::vector<Vector2d>& p2, double eps) {
  json j = {{"kind", "relative_pose"}, {"K1", Mat(Intrinsics())}, {"K2", Mat(Intrinsics())},
            {"epsilon", eps}};
  j["pixels1"] = json::array();
  j["pixels2"] = json::array();
  for (const auto& p : p1) j["pixels1"].push_back(Px(p));
  for (const auto& p : p2) j["pixels2"].push_back(Px(p));
  return j;
}

Vector3d Bearing(const json& px) {
  return (Intrinsics().inverse() * Vector3d(px[0].get<double>(), px[1].get<double>(), 1.0))
      .normalized();
}

std::vector<int> EssentialInliers(const json& pb, const Matrix3d& E) {
  std::vector<int> in;
  const double eps = pb["epsilon"].get<double>();
  for (size_t i = 0; i < pb["pixels1"].size(); ++i) {
    if (std::abs(Bearing(pb["pixels2"][i]).dot(E * Bearing(pb["pixels1"][i]))) <= eps) {
      in.push_back(static_cast<int>(i));
    }
  }
  return in;
}

Matrix3d Skew(const Vector3d& v) {
  Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// View 1 at the origin (x_cam = X), view 2 with X2 = R X1 + t; pixels of both views.
struct TwoViews {
  std::vector<Vector2d> p1, p2;
  Matrix3d R = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
};

void ObserveTwo(const std::vector<Vector3d>& X, std::mt19937_64& rng, double sigma, TwoViews* v) {
  std::normal_distribution<double> g(0.0, sigma);
  for (const auto& p : X) {
    Vector2d a, b;
    ASSERT_TRUE(Project(Intrinsics(), Matrix3d::Identity(), Vector3d::Zero(), p, &a));
    ASSERT_TRUE(Project(Intrinsics(), v->R, v->t, p, &b));
    v->p1.push_back(a + Vector2d(g(rng), g(rng)));
    v->p2.push_back(b + Vector2d(g(rng), g(rng)));
  }
}

std::vector<Vector3d> PointsInFront(std::mt19937_64& rng, int n, double depth_lo, double depth_hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> X;
  const Matrix3d Kinv = Intrinsics().inverse();
  for (int i = 0; i < n; ++i) {
    const double d = depth_lo + (depth_hi - depth_lo) * u(rng);
    X.push_back(d * (Kinv * Vector3d(40 + 560 * u(rng), 40 + 400 * u(rng), 1.0)));
  }
  return X;
}

// Witnesses for a consensus claim: for rotations near `R0` and at random, translations
// orthogonal to two bands' normals (where the band arrangement's vertices lie).
int BestEssentialWitness(const json& pb, const Matrix3d& R0, std::mt19937_64& rng) {
  const int n = static_cast<int>(pb["pixels1"].size());
  std::normal_distribution<double> g(0.0, 0.05);
  int best = 0;
  for (int k = 0; k < 150; ++k) {
    Matrix3d R = k == 0 ? R0 : RandomRotation(rng);
    if (k > 0 && k < 100) {
      const Vector3d w(g(rng), g(rng), g(rng));
      R = Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? Vector3d(w.normalized()) : Vector3d::UnitX()) *
          R0;
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Vector3d ni = (R * Bearing(pb["pixels1"][i])).cross(Bearing(pb["pixels2"][i]));
        const Vector3d nj = (R * Bearing(pb["pixels1"][j])).cross(Bearing(pb["pixels2"][j]));
        const Vector3d t = ni.cross(nj);
        if (!(t.norm() > 1e-12)) continue;
        best = std::max(best, static_cast<int>(EssentialInliers(pb, Skew(t.normalized()) * R).size()));
      }
  }
  return best;
}

void ExpectEssentialClaim(const json& pb, const Solved& s) {
  const Matrix3d E = ReadMat(s.r.result.at("model").at("E"));
  ExpectConsensusClaim(s, EssentialInliers(pb, E));
}

TwoViews GeneralMotion() {
  TwoViews v;
  v.R = Eigen::AngleAxisd(0.1, Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  v.t = Vector3d(-1, 0.1, 0.05);
  return v;
}

TEST(DegenerateRelativePose, CollinearPointsAreBadInput) {
  std::mt19937_64 rng(31);
  std::vector<Vector3d> X;
  for (int i = 0; i < 8; ++i) X.emplace_back(-1.0 + 0.3 * i, -0.5 + 0.1 * i, 5.0 + 0.2 * i);
  TwoViews v = GeneralMotion();
  ObserveTwo(X, rng, 0.0, &v);
  ExpectBadInput(SolveJson(RelativeProblem(v.p1, v.p2, 0.004)), "degenerate configuration");
}

TEST(DegenerateRelativePose, CoincidentPointsAreBadInput) {
  const std::vector<Vector2d> p1(7, Vector2d(300, 200)), p2(7, Vector2d(320, 210));
  ExpectBadInput(SolveJson(RelativeProblem(p1, p2, 0.004)), "identical");
}

TEST(DegenerateRelativePose, PlanarSceneIsBadInput) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> X;
  for (int i = 0; i < 10; ++i) {
    const double a = 2 * u(rng), b = 1.5 * u(rng);
    X.emplace_back(a, b, 6.0 + 0.3 * a - 0.2 * b);  // a tilted plane
  }
  TwoViews v = GeneralMotion();
  ObserveTwo(X, rng, 0.0, &v);
  ExpectBadInput(SolveJson(RelativeProblem(v.p1, v.p2, 0.004)), "homography");
}

TEST(DegenerateRelativePose, ZeroBaselineIsBadInput) {
  std::mt19937_64 rng(33);
  TwoViews v = GeneralMotion();
  v.t = Vector3d::Zero();
  ObserveTwo(PointsInFront(rng, 8, 4, 8), rng, 0.2, &v);
  ExpectBadInput(SolveJson(RelativeProblem(v.p1, v.p2, 0.004)), "zero parallax");
}

TEST(DegenerateRelativePose, PointsAtInfinityAreBadInput) {
  // A baseline of 1 but points a million units away: a pure rotation in the images.
  std::mt19937_64 rng(34);
  TwoViews v = GeneralMotion();
  ObserveTwo(PointsInFront(rng, 8, 1e6, 2e6), rng, 0.2, &v);
  ExpectBadInput(SolveJson(RelativeProblem(v.p1, v.p2, 0.004)), "zero parallax");
}

TEST(DegenerateRelativePose, AllOutliersGiveAHonestResult) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector2d> p1, p2;
  for (int i = 0; i < 7; ++i) {
    p1.emplace_back(640 * u(rng), 480 * u(rng));
    p2.emplace_back(640 * u(rng), 480 * u(rng));
  }
  const json pb = RelativeProblem(p1, p2, 0.004);
  const Solved s = SolveJson(pb);
  ExpectEssentialClaim(pb, s);
  const int k = s.r.result["num_inliers"].get<int>();
  EXPECT_GE(k, 4);  // two rotation conditions leave a family explaining any 4 matches
  EXPECT_LE(BestEssentialWitness(pb, ReadMat(s.r.result["model"]["R"]), rng),
            s.r.result["upper_bound"].get<int>());
}

TEST(DegenerateRelativePose, DuplicateMatchesCountTwice) {
  std::mt19937_64 rng(36);
  TwoViews v = GeneralMotion();
  ObserveTwo(PointsInFront(rng, 6, 4, 8), rng, 0.3, &v);
  const json once = RelativeProblem(v.p1, v.p2, 0.004);
  v.p1.push_back(v.p1[2]);
  v.p2.push_back(v.p2[2]);
  const json twice = RelativeProblem(v.p1, v.p2, 0.004);
  const Solved a = SolveJson(once), b = SolveJson(twice);
  ExpectEssentialClaim(once, a);
  ExpectEssentialClaim(twice, b);
  ASSERT_EQ(a.r.outcome, Outcome::Certified) << a.r.result.dump();
  ASSERT_EQ(b.r.outcome, Outcome::Certified) << b.r.result.dump();
  EXPECT_EQ(a.r.result["num_inliers"].get<int>(), 6);
  EXPECT_EQ(b.r.result["num_inliers"].get<int>(), 7);
}

// ---- triangulation --------------------------------------------------------------------------

struct View {
  Matrix3d R;
  Vector3d t;
};

View ViewAt(const Vector3d& centre, const Vector3d& target) {
  View v;
  v.R = LookAt(centre, target);
  v.t = -v.R * centre;
  return v;
}

json TriangulationProblem(const std::vector<View>& views, const std::vector<Vector2d>& obs,
                          double threshold_px) {
  json j = {{"kind", "triangulation"}, {"threshold_px", threshold_px}};
  j["cameras"] = json::array();
  j["observations"] = json::array();
  for (const View& v : views) {
    j["cameras"].push_back({{"K", Mat(Intrinsics())}, {"R", Mat(v.R)}, {"t", Vec(v.t)}});
  }
  for (const auto& o : obs) j["observations"].push_back(Px(o));
  return j;
}

std::vector<Vector2d> ObserveViews(const std::vector<View>& views, const Vector3d& X,
                                   std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<Vector2d> obs;
  for (const View& v : views) {
    Vector2d px;
    EXPECT_TRUE(Project(Intrinsics(), v.R, v.t, X, &px));
    obs.push_back(px + Vector2d(g(rng), g(rng)));
  }
  return obs;
}

// Our own truncated least-squares cost (px^2), a view counting only with positive depth; for
// the non-robust relaxations ("t", "tf") the plain least-squares cost over all views.
class TlsCost {
 public:
  explicit TlsCost(const json& pb) {
    const std::string r = pb.value("relaxation", "auto");
    c_ = r == "t" || r == "tf" ? std::numeric_limits<double>::infinity()
                               : std::pow(pb["threshold_px"].get<double>(), 2);
    for (size_t i = 0; i < pb["cameras"].size(); ++i) {
      const auto& cam = pb["cameras"][i];
      K_.push_back(ReadMat(cam["K"]));
      R_.push_back(ReadMat(cam["R"]));
      t_.push_back(ReadVec(cam["t"]));
      obs_.emplace_back(pb["observations"][i][0].get<double>(), pb["observations"][i][1].get<double>());
    }
  }
  double operator()(const Vector3d& X) const {
    double cost = 0.0;
    for (size_t i = 0; i < K_.size(); ++i) {
      Vector2d px;
      const bool ok = Project(K_[i], R_[i], t_[i], X, &px);
      cost += ok ? std::min((px - obs_[i]).squaredNorm(), c_) : c_;
    }
    return cost;
  }

 private:
  double c_ = 0.0;
  std::vector<Matrix3d> K_, R_;
  std::vector<Vector3d> t_;
  std::vector<Vector2d> obs_;
};

// The triangulation claim: the reported cost is the TLS cost of the reported point; the lower
// bound is below the cost of every witness point (pairwise ray midpoints, the planted point and
// perturbations of them); "certified" means cost == bound.
void ExpectTriangulationClaim(const json& pb, const Solved& s, const std::vector<Vector3d>& extra) {
  ASSERT_NE(s.r.outcome, Outcome::BadInput) << s.r.error;
  const json& j = s.r.result;
  const TlsCost Tls(pb);
  const Vector3d X = ReadVec(j.at("point"));
  const double cost = j.at("cost").get<double>(), bound = j.at("lower_bound").get<double>();
  const double tol = 1e-5 * std::max(cost, 1.0);
  EXPECT_NEAR(Tls(X), cost, tol);
  EXPECT_LE(bound, cost + tol);
  std::vector<Vector3d> witnesses = extra;
  const int n = static_cast<int>(pb["cameras"].size());
  std::vector<Vector3d> centre(n), ray(n);
  for (int i = 0; i < n; ++i) {
    const auto& cam = pb["cameras"][i];
    const Matrix3d R = ReadMat(cam["R"]);
    centre[i] = -R.transpose() * ReadVec(cam["t"]);
    const Vector3d o(pb["observations"][i][0].get<double>(), pb["observations"][i][1].get<double>(), 1);
    ray[i] = (R.transpose() * (ReadMat(cam["K"]).inverse() * o)).normalized();
  }
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      // Closest points of the two rays (skipped when parallel).
      const Vector3d w = centre[a] - centre[b];
      const double d1 = ray[a].dot(ray[b]), den = 1 - d1 * d1;
      if (!(den > 1e-12)) continue;
      const double sa = (d1 * ray[b].dot(w) - ray[a].dot(w)) / den;
      const double sb = (ray[b].dot(w) - d1 * ray[a].dot(w)) / den;
      witnesses.push_back(0.5 * (centre[a] + sa * ray[a] + centre[b] + sb * ray[b]));
    }
  // Each witness polished by a compass search on our own cost (a local minimum nearby).
  for (Vector3d& W : witnesses) {
    if (!W.allFinite()) continue;
    double f = Tls(W);
    int evaluations = 0;  // capped: along a point at infinity the cost decreases forever
    for (double step = 0.1 * std::max(1.0, W.norm());
         step > 1e-7 * std::max(1.0, W.norm()) && evaluations < 3000; evaluations += 6) {
      bool moved = false;
      for (int axis = 0; axis < 6; ++axis) {
        Vector3d trial = W;
        trial[axis / 2] += axis % 2 ? -step : step;
        const double ft = Tls(trial);
        if (ft < f) {
          f = ft;
          W = trial;
          moved = true;
        }
      }
      if (!moved) step *= 0.5;
    }
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.01);
  const size_t base = witnesses.size();
  for (size_t k = 0; k < base; ++k)
    for (int m = 0; m < 20; ++m) witnesses.push_back(witnesses[k] + Vector3d(g(rng), g(rng), g(rng)));
  for (const Vector3d& W : witnesses) {
    if (W.allFinite()) {
      EXPECT_GE(Tls(W), bound - tol) << W.transpose();
    }
  }
  if (s.r.outcome == Outcome::Certified) {
    EXPECT_EQ(j.at("status"), "certified");
    EXPECT_NEAR(cost, bound, tol);
  } else {
    EXPECT_NE(j.at("status"), "certified");
  }
}

std::vector<View> RingOfViews(int n, double radius, const Vector3d& target) {
  std::vector<View> v;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n + 0.3;
    v.push_back(ViewAt(Vector3d(radius * std::cos(a), radius * std::sin(a), 0.8 * std::cos(3 * a)), target));
  }
  return v;
}

TEST(DegenerateTriangulation, CollinearCentresPointOffTheLine) {
  // Camera centres on one line (a forward/sideways video track), the point off it.
  std::mt19937_64 rng(41);
  const Vector3d X(0.2, 0.1, 0.0);
  std::vector<View> views;
  for (int i = 0; i < 5; ++i) views.push_back(ViewAt(Vector3d(-2.0 + i, -4.0, 0.0), X));
  const json pb = TriangulationProblem(views, ObserveViews(views, X, rng, 1.0), 20.0);
  const Solved s = SolveJson(pb);
  ExpectTriangulationClaim(pb, s, {X});
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_LT((ReadVec(s.r.result["point"]) - X).norm(), 0.1);
}

TEST(DegenerateTriangulation, PointOnTheLineOfCentres) {
  // Every ray is the same line (the point lies on the line through the centres): zero
  // triangulation angle, the depth is undetermined.
  std::vector<View> views;
  const Vector3d X = Vector3d::Zero();
  for (int i = 0; i < 4; ++i) views.push_back(ViewAt(Vector3d(3.0 + i, 0.0, 0.0), X));
  std::mt19937_64 rng(42);
  const json pb = TriangulationProblem(views, ObserveViews(views, X, rng, 0.0), 20.0);
  const Solved s = SolveJson(pb);
  // The optimum value (0) is attained along the whole common ray in front of the cameras: a
  // certificate of the value is true, the point is one of many.
  ExpectTriangulationClaim(pb, s, {X, Vector3d(1.0, 0, 0), Vector3d(-5.0, 0, 0)});
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_NEAR(s.r.result["cost"].get<double>(), 0.0, 1e-6);
  const Vector3d P = ReadVec(s.r.result["point"]);
  EXPECT_LT(std::hypot(P.y(), P.z()), 1e-6);  // on the common ray
  EXPECT_LT(P.x(), 3.0);                      // in front of every camera
}

TEST(DegenerateTriangulation, CoplanarCentresAreNeverFalselyCertified) {
  // Paper Appendix A: centres and point in one plane; the epipolar relaxations can be rank
  // one at reprojections no 3D point explains.  Each relaxation: a certificate must hold.
  for (const char* relaxation : {"t", "rt", "auto"}) {
    for (unsigned seed = 0; seed < 2; ++seed) {
      std::mt19937_64 rng(43 + seed);
      const Vector3d X(0.1, -0.2, 0.0);
      std::vector<View> views;
      for (int i = 0; i < 4; ++i) {
        const double a = 2 * M_PI * i / 4 + 0.3;
        views.push_back(ViewAt(Vector3d(2 * std::cos(a), 2 * std::sin(a), 0.0), Vector3d::Zero()));
      }
      json pb = TriangulationProblem(views, ObserveViews(views, X, rng, 5.0), 200.0);
      pb["relaxation"] = relaxation;
      SCOPED_TRACE(std::string(relaxation) + " seed " + std::to_string(seed));
      const Solved s = SolveJson(pb);
      ExpectTriangulationClaim(pb, s, {X});
      ::testing::Test::RecordProperty(std::string(relaxation) + "_seed" + std::to_string(seed),
                                      api::ToString(s.r.outcome));
    }
  }
}

TEST(DegenerateTriangulation, ZeroBaselineIsBadInput) {
  // Every camera at one centre (a rotating camera): all rays meet only there, so the depth of
  // the point is undetermined.
  std::vector<View> views;
  const Vector3d C(0.5, -1.0, 0.2);
  const Vector3d X(0.0, 2.0, 0.0);
  for (int i = 0; i < 4; ++i) views.push_back(ViewAt(C, X + Vector3d(0.1 * i, 0, -0.05 * i)));
  std::mt19937_64 rng(45);
  const json pb = TriangulationProblem(views, ObserveViews(views, X, rng, 0.5), 20.0);
  ExpectBadInput(SolveJson(pb), "undetermined");
}

TEST(DegenerateTriangulation, RepeatedCameraOnlyIsBadInput) {
  // One camera and its observation listed n times: coincident centres as well.
  const View v = ViewAt(Vector3d(0, 0, -4), Vector3d::Zero());
  const std::vector<View> views(3, v);
  std::mt19937_64 rng(46);
  const json pb = TriangulationProblem(views, ObserveViews(views, Vector3d(0.1, 0, 0), rng, 0.0), 20.0);
  ExpectBadInput(SolveJson(pb), "undetermined");
}

TEST(DegenerateTriangulation, VeryDistantPoint) {
  // Baseline 4, point 1e5 away: the rays are nearly parallel.  No NaN; the claim holds.
  std::mt19937_64 rng(47);
  const Vector3d X(1e5, 2e4, 1e3);
  const std::vector<View> views = RingOfViews(5, 2.0, X);
  const json pb = TriangulationProblem(views, ObserveViews(views, X, rng, 1.0), 20.0);
  const Solved s = SolveJson(pb);
  ExpectTriangulationClaim(pb, s, {X, 10.0 * X, 0.1 * X});
}

TEST(DegenerateTriangulation, PointAtInfinity) {
  // Noise-free observations of a direction (a point at infinity): the cost tends to 0 along
  // the direction but no finite point attains it.  No NaN; any claim holds.
  const Vector3d d = Vector3d(1, 0.2, 0.1).normalized();
  std::vector<View> views = RingOfViews(5, 2.0, 1e3 * d);
  std::vector<Vector2d> obs;
  for (const View& v : views) {
    const Vector3d p = Intrinsics() * (v.R * d);
    obs.push_back(p.head<2>() / p.z());
  }
  const json pb = TriangulationProblem(views, obs, 20.0);
  const Solved s = SolveJson(pb);
  ExpectTriangulationClaim(pb, s, {1e4 * d, 1e6 * d});
  // The infimum is 0: a certified cost can only be 0 within the certificate's tolerance
  // (cost - bound <= 1e-5 px^2), i.e. a point far enough along d.
  if (s.r.outcome == Outcome::Certified) {
    EXPECT_LE(s.r.result["cost"].get<double>(), 2e-5);
    EXPECT_GT(ReadVec(s.r.result["point"]).dot(d), 1e4);
  }
}

TEST(DegenerateTriangulation, AllOutliersGiveAHonestResult) {
  std::mt19937_64 rng(48);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<View> views = RingOfViews(5, 2.0, Vector3d::Zero());
  std::vector<Vector2d> obs;
  for (int i = 0; i < 5; ++i) obs.emplace_back(640 * u(rng), 480 * u(rng));
  const json pb = TriangulationProblem(views, obs, 5.0);
  const Solved s = SolveJson(pb);
  ExpectTriangulationClaim(pb, s, {Vector3d::Zero()});
}

TEST(DegenerateTriangulation, DuplicateObservationCountsTwice) {
  // One view listed twice (same camera, same pixel) among four general views: a weight of two.
  std::mt19937_64 rng(49);
  const Vector3d X(0.1, 0.2, -0.1);
  std::vector<View> views = RingOfViews(4, 2.0, Vector3d::Zero());
  std::vector<Vector2d> obs = ObserveViews(views, X, rng, 1.0);
  views.push_back(views[1]);
  obs.push_back(obs[1]);
  const json pb = TriangulationProblem(views, obs, 20.0);
  const Solved s = SolveJson(pb);
  ExpectTriangulationClaim(pb, s, {X});
  ASSERT_EQ(s.r.outcome, Outcome::Certified) << s.r.result.dump();
  EXPECT_EQ(ReadInts(s.r.result["inliers"]), (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace certigeo
