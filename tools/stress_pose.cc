// `certigeo bench stress` runs of the pose modules.  The independent check uses OpenGV's
// minimal solvers (Kneip P3P, Stewenius five-point) on random minimal samples — code that
// shares nothing with our modules — and scores every candidate with the module's own
// criterion (relative pose: after projecting it to an essential matrix); a certified optimum
// that such a candidate (or the planted truth) beats is a contradiction.
#include <algorithm>
#include <random>
#include <string>

#include <Eigen/Core>
#include <opengv/absolute_pose/CentralAbsoluteAdapter.hpp>
#include <opengv/absolute_pose/methods.hpp>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/relative_pose.h"
#include "tools/stress_tally.h"

namespace certigeo::cli::stress_pose {

namespace {

constexpr int kSamples = 300;       // minimal samples of the independent check per problem
constexpr double kTimeLimitS = 5;  // per solve: an uncertified result is simply not a claim

// ---- absolute pose ----------------------------------------------------------------------

int IndependentAbsoluteConsensus(const absolute_pose::AbsolutePoseData& d, std::mt19937_64& rng) {
  opengv::bearingVectors_t bearings;
  opengv::points_t points;
  const Eigen::Matrix3d Kinv = d.K.inverse();
  for (int i = 0; i < d.size(); ++i) {
    bearings.push_back((Kinv * d.pixels[i].homogeneous()).normalized());
    points.push_back(d.points[i]);
  }
  opengv::absolute_pose::CentralAbsoluteAdapter adapter(bearings, points);
  std::uniform_int_distribution<int> pick(0, d.size() - 1);
  int best = 0;
  for (int s = 0; s < kSamples; ++s) {
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    for (const opengv::transformation_t& T :
         opengv::absolute_pose::p3p_kneip(adapter, std::vector<int>{a, b, c})) {
      if (!T.allFinite()) continue;
      absolute_pose::PoseModel m;  // OpenGV gives camera-to-world [R | C]
      m.R = T.block<3, 3>(0, 0).transpose();
      m.t = -m.R * T.col(3);
      best = std::max(best, static_cast<int>(absolute_pose::InlierSet(d, m).size()));
    }
  }
  return best;
}

StressTally StressAbsolutePose(int count, std::uint64_t seed) {
  StressTally t("absolute_pose");
  std::mt19937_64 rng(seed + 202);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    const int n = std::uniform_int_distribution<int>(6, 24)(rng);
    const double outliers = 0.6 * unit(rng);
    const double noise = unit(rng) < 0.5 ? 0.5 : 1.5;  // 1.5 px: near the 2 px threshold
    const absolute_pose::SyntheticScene scene =
        absolute_pose::MakeSyntheticScene(n, outliers, noise, 2.0, rng());
    absolute_pose::SolveOptions o;
    o.num_threads = 1;
    o.time_limit_s = kTimeLimitS;
    const absolute_pose::SolveResult r = absolute_pose::SolveAbsolutePose(scene.data, o);
    if (r.status == "invalid_input") {
      t.Rejected();
      continue;
    }
    const bool claims = r.status == "optimal";
    t.Count(claims);
    if (r.inliers != absolute_pose::InlierSet(scene.data, r.model) ||
        r.num_inliers > r.upper_bound) {
      t.Contradiction("scene " + std::to_string(k) + ": reported inliers inconsistent");
      continue;
    }
    if (!claims) continue;
    t.CrossChecked();
    const int truth = static_cast<int>(absolute_pose::InlierSet(scene.data, scene.truth).size());
    const int other = std::max(truth, IndependentAbsoluteConsensus(scene.data, rng));
    if (other > r.num_inliers) {
      t.Contradiction("scene " + std::to_string(k) + " (n=" + std::to_string(n) + "): optimal " +
                      std::to_string(r.num_inliers) + " but an independent pose has " +
                      std::to_string(other));
    }
  }
  return t;
}

// ---- relative pose ----------------------------------------------------------------------


int IndependentRelativeConsensus(const relative_pose::RelativePoseData& d, std::mt19937_64& rng) {
  opengv::bearingVectors_t b1, b2;
  for (const Eigen::Vector3d& f : d.Bearings1()) b1.push_back(f);
  for (const Eigen::Vector3d& f : d.Bearings2()) b2.push_back(f);
  opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);
  std::uniform_int_distribution<int> pick(0, d.size() - 1);
  int best = 0;
  for (int s = 0; s < kSamples; ++s) {
    std::vector<int> idx;
    while (idx.size() < 5) {
      const int i = pick(rng);
      if (std::find(idx.begin(), idx.end(), i) == idx.end()) idx.push_back(i);
    }
    for (const opengv::essential_t& E : opengv::relative_pose::fivept_nister(adapter, idx)) {
      if (!E.allFinite()) continue;
      // Either orientation of OpenGV's convention is an essential matrix, hence a valid model
      // for our criterion |f2' E f1| <= eps; score both.
      // Projected to U diag(1, 1, 0) V' (a true normalized essential matrix, |t| = 1): the
      // five-point roots are essential only up to rounding, and on degenerate samples not at
      // all (singular values like (1, 0.05, 0.001) were seen), which would score a matrix
      // outside the model set.
      for (const Eigen::Matrix3d& cand :
           {relative_pose::ProjectToEssential(E), relative_pose::ProjectToEssential(E.transpose())}) {
        best = std::max(best, static_cast<int>(relative_pose::InlierSet(d, cand).size()));
      }
    }
  }
  return best;
}

StressTally StressRelativePose(int count, std::uint64_t seed) {
  StressTally t("relative_pose");
  std::mt19937_64 rng(seed + 303);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    const int n = std::uniform_int_distribution<int>(6, 12)(rng);
    const double outliers = 0.6 * unit(rng);
    const double noise = unit(rng) < 0.5 ? 0.3 : 1.0;
    const relative_pose::SyntheticScene scene =
        relative_pose::MakeSyntheticScene(n, outliers, noise, 0.004, rng());
    relative_pose::SolveOptions o;
    o.num_threads = 1;
    o.time_limit_s = kTimeLimitS;
    const relative_pose::SolveResult r = relative_pose::SolveRelativePose(scene.data, o);
    if (r.status == "invalid_input") {
      t.Rejected();
      continue;
    }
    const bool claims = r.status == "optimal";
    t.Count(claims);
    if (r.inliers != relative_pose::InlierSet(scene.data, r.model.E) ||
        r.num_inliers > r.upper_bound) {
      t.Contradiction("scene " + std::to_string(k) + ": reported inliers inconsistent");
      continue;
    }
    if (!claims) continue;
    t.CrossChecked();
    const int truth = static_cast<int>(relative_pose::InlierSet(scene.data, scene.truth.E).size());
    const int other = std::max(truth, IndependentRelativeConsensus(scene.data, rng));
    if (other > r.num_inliers) {
      t.Contradiction("scene " + std::to_string(k) + " (n=" + std::to_string(n) + "): optimal " +
                      std::to_string(r.num_inliers) + " but an independent E has " +
                      std::to_string(other));
    }
  }
  return t;
}

const bool kRegisteredStressAbsolutePose =
    RegisterStressModule({"absolute_pose", &StressAbsolutePose});
const bool kRegisteredStressRelativePose =
    RegisterStressModule({"relative_pose", &StressRelativePose});

}  // namespace

}  // namespace certigeo::cli::stress_pose
