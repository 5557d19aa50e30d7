#include "bench/opengv_peers.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <opengv/absolute_pose/CentralAbsoluteAdapter.hpp>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac/SampleConsensusProblem.hpp>
#include <opengv/sac_problems/absolute_pose/AbsolutePoseSacProblem.hpp>
#include <opengv/sac_problems/relative_pose/CentralRelativePoseSacProblem.hpp>
#include <opengv/types.hpp>

#include "bench/compare_thresholds.h"

namespace certigeo::bench {

namespace {

using Clock = std::chrono::steady_clock;

double MeanFocal(const Eigen::Matrix3d& K) { return 0.5 * (K(0, 0) + K(1, 1)); }

opengv::bearingVectors_t Bearings(const std::vector<Eigen::Vector2d>& px, const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d Kinv = K.inverse();
  opengv::bearingVectors_t f;
  f.reserve(px.size());
  for (const auto& x : px) f.push_back((Kinv * Eigen::Vector3d(x.x(), x.y(), 1.0)).normalized());
  return f;
}

/// OpenGV's camera-to-world [R | C] to the module's world-to-camera pose.
absolute_pose::PoseModel FromOpengvAbsolute(const opengv::transformation_t& T) {
  absolute_pose::PoseModel m;
  m.R = T.block<3, 3>(0, 0).transpose();
  m.t = -m.R * T.col(3);
  return m;
}

/// OpenGV's X1 = R12 X2 + t12 (t12 not unit) to X2 = R X1 + t with |t| = 1.
relative_pose::RelativePoseModel FromOpengvRelative(const opengv::transformation_t& T) {
  relative_pose::RelativePoseModel m;
  m.R = T.block<3, 3>(0, 0).transpose();
  const Eigen::Vector3d t = -m.R * T.col(3);
  m.t = t.norm() > 0.0 ? Eigen::Vector3d(t.normalized()) : Eigen::Vector3d::UnitX();
  m.E = EssentialFromPose(m.R, m.t);
  return m;
}

/// Sim(3) sample consensus for OpenGV's Ransac: model [sR | t] (3x4), v = sR u + t.
class SimilaritySacProblem : public opengv::sac::SampleConsensusProblem<opengv::transformation_t> {
 public:
  using model_t = opengv::transformation_t;

  explicit SimilaritySacProblem(const similarity::SimilarityData& data)
      : opengv::sac::SampleConsensusProblem<model_t>(/*randomSeed=*/false), data_(data) {
    setUniformIndices(data.size());
  }

  int getSampleSize() const override { return 3; }

  bool computeModelCoefficients(const std::vector<int>& indices, model_t& out) const override {
    return Fit(indices, &out);
  }

  void optimizeModelCoefficients(const std::vector<int>& inliers, const model_t& model,
                                 model_t& optimized) override {
    if (!Fit(inliers, &optimized)) optimized = model;
  }

  void getSelectedDistancesToModel(const model_t& model, const std::vector<int>& indices,
                                   std::vector<double>& scores) const override {
    scores.resize(indices.size());
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(indices[k]);
      scores[k] = (model.block<3, 3>(0, 0) * data_.source[i] + model.col(3) - data_.target[i]).norm();
    }
  }

 private:
  /// Umeyama with scale; rejects degenerate samples and scales outside the module's range
  /// (the problem's feasible set).
  bool Fit(const std::vector<int>& idx, model_t* out) const {
    if (idx.size() < 3) return false;
    Eigen::Matrix3Xd src(3, idx.size()), dst(3, idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      src.col(static_cast<Eigen::Index>(k)) = data_.source[static_cast<std::size_t>(idx[k])];
      dst.col(static_cast<Eigen::Index>(k)) = data_.target[static_cast<std::size_t>(idx[k])];
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/true);
    if (!T.allFinite()) return false;
    const double s = std::cbrt(T.block<3, 3>(0, 0).determinant());
    if (!(s >= data_.scale_min && s <= data_.scale_max)) return false;
    *out = T.block<3, 4>(0, 0);
    return true;
  }

  const similarity::SimilarityData& data_;
};

similarity::SimilarityModel FromSim(const opengv::transformation_t& T) {
  similarity::SimilarityModel m;
  const Eigen::Matrix3d sR = T.block<3, 3>(0, 0);
  m.scale = std::cbrt(sR.determinant());
  m.R = sR / m.scale;
  m.t = T.col(3);
  return m;
}

/// Runs the RANSAC loop with the sized cap; fills iterations / cap; false when no model.
template <class Problem>
bool RunRansac(std::shared_ptr<Problem> problem, double threshold, const PeerOptions& o,
               int sample_size, opengv::sac::Ransac<Problem>* ransac, int* iterations, int* cap) {
  ransac->sac_model_ = problem;
  ransac->threshold_ = threshold;
  ransac->probability_ = o.probability;
  *cap = RansacTrialsNeeded(o.expected_inlier_ratio, sample_size, o.probability,
                            o.min_iterations, o.max_iterations);
  ransac->max_iterations_ = *cap;
  const bool ok = ransac->computeModel(0);
  *iterations = ransac->iterations_;
  return ok;
}

}  // namespace

AbsolutePeerResult OpengvAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                      const PeerOptions& options) {
  using opengv::sac_problems::absolute_pose::AbsolutePoseSacProblem;
  AbsolutePeerResult r;
  const auto t0 = Clock::now();
  const opengv::bearingVectors_t f = Bearings(data.pixels, data.K);
  opengv::points_t p(data.points.begin(), data.points.end());
  opengv::absolute_pose::CentralAbsoluteAdapter adapter(f, p);
  auto problem = std::make_shared<AbsolutePoseSacProblem>(adapter, AbsolutePoseSacProblem::KNEIP,
                                                          /*randomSeed=*/false);
  opengv::sac::Ransac<AbsolutePoseSacProblem> ransac;
  const double thr = OpengvAbsoluteThreshold(data.epsilon, MeanFocal(data.K));
  if (!RunRansac(problem, thr, options, 4, &ransac, &r.iterations, &r.iteration_cap)) {
    r.message = "OpenGV RANSAC found no model";
    r.time_s = SecondsSince(t0);
    return r;
  }
  const absolute_pose::PoseModel raw = FromOpengvAbsolute(ransac.model_coefficients_);
  r.model = raw;
  r.ok = true;
  if (ransac.inliers_.size() >= 4) {
    opengv::transformation_t refined;
    problem->optimizeModelCoefficients(ransac.inliers_, ransac.model_coefficients_, refined);
    if (refined.allFinite()) {
      const absolute_pose::PoseModel m = FromOpengvAbsolute(refined);
      if (absolute_pose::InlierSet(data, m).size() >= absolute_pose::InlierSet(data, raw).size())
        r.model = m;
    }
  }
  r.time_s = SecondsSince(t0);
  return r;
}

RelativePeerResult OpengvRelativePose(const relative_pose::RelativePoseData& data,
                                      const PeerOptions& options) {
  using opengv::sac_problems::relative_pose::CentralRelativePoseSacProblem;
  RelativePeerResult r;
  const auto t0 = Clock::now();
  const opengv::bearingVectors_t f1 = Bearings(data.pixels1, data.K1);
  const opengv::bearingVectors_t f2 = Bearings(data.pixels2, data.K2);
  opengv::relative_pose::CentralRelativeAdapter adapter(f1, f2);
  auto problem = std::make_shared<CentralRelativePoseSacProblem>(
      adapter, CentralRelativePoseSacProblem::STEWENIUS, /*randomSeed=*/false);
  opengv::sac::Ransac<CentralRelativePoseSacProblem> ransac;
  if (!RunRansac(problem, OpengvRelativeThreshold(data.epsilon), options, 8, &ransac,
                 &r.iterations, &r.iteration_cap)) {
    r.message = "OpenGV RANSAC found no model";
    r.time_s = SecondsSince(t0);
    return r;
  }
  const relative_pose::RelativePoseModel raw = FromOpengvRelative(ransac.model_coefficients_);
  r.model = raw;
  r.ok = true;
  if (ransac.inliers_.size() >= 8) {
    opengv::transformation_t refined;
    problem->optimizeModelCoefficients(ransac.inliers_, ransac.model_coefficients_, refined);
    if (refined.allFinite() && refined.col(3).norm() > 0.0) {
      const relative_pose::RelativePoseModel m = FromOpengvRelative(refined);
      if (relative_pose::InlierSet(data, m.E).size() >= relative_pose::InlierSet(data, raw.E).size())
        r.model = m;
    }
  }
  r.time_s = SecondsSince(t0);
  return r;
}

SimilarityPeerResult OpengvSimilarity(const similarity::SimilarityData& data,
                                      const PeerOptions& options) {
  SimilarityPeerResult r;
  const auto t0 = Clock::now();
  auto problem = std::make_shared<SimilaritySacProblem>(data);
  opengv::sac::Ransac<SimilaritySacProblem> ransac;
  if (!RunRansac(problem, data.epsilon, options, 3, &ransac, &r.iterations, &r.iteration_cap)) {
    r.message = "OpenGV RANSAC found no model";
    r.time_s = SecondsSince(t0);
    return r;
  }
  const similarity::SimilarityModel raw = FromSim(ransac.model_coefficients_);
  r.model = raw;
  r.ok = true;
  if (ransac.inliers_.size() >= 3) {
    opengv::transformation_t refined;
    problem->optimizeModelCoefficients(ransac.inliers_, ransac.model_coefficients_, refined);
    const similarity::SimilarityModel m = FromSim(refined);
    if (similarity::InlierSet(data, m).size() >= similarity::InlierSet(data, raw).size()) r.model = m;
  }
  r.time_s = SecondsSince(t0);
  return r;
}

Eigen::Matrix3d EssentialFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix3d tx;
  tx << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  return tx * R;
}

}  // namespace certigeo::bench
