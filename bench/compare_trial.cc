#include "bench/compare_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "bench/opencv_peers.h"
#include "bench/opengv_peers.h"
#include "problems/similarity/solve_similarity.h"

namespace certigeo::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double RotationErrorDeg(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_gt) {
  const double c = std::clamp(0.5 * ((R * R_gt.transpose()).trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

MethodOutcome FailedOutcome(const std::string& method, const std::string& status,
                            const std::string& message, double time_s) {
  MethodOutcome m;
  m.method = method;
  m.status = status;
  m.message = message;
  m.time_s = time_s;
  m.rot_err_deg = kNaN;
  m.trans_err = kNaN;
  return m;
}

// ---- per-problem scoring --------------------------------------------------------------------

void ScoreAbsolute(const absolute_pose::AbsolutePoseData& data, const absolute_pose::PoseModel& m,
                   const std::optional<absolute_pose::PoseModel>& truth, MethodOutcome* out) {
  out->inliers = static_cast<int>(absolute_pose::InlierSet(data, m).size());
  out->rot_err_deg = truth ? RotationErrorDeg(m.R, truth->R) : kNaN;
  out->trans_err = truth ? ((-m.R.transpose() * m.t) - (-truth->R.transpose() * truth->t)).norm()
                         : kNaN;
}

void ScoreRelative(const relative_pose::RelativePoseData& data,
                   const relative_pose::RelativePoseModel& m,
                   const std::optional<relative_pose::RelativePoseModel>& truth,
                   MethodOutcome* out) {
  out->inliers = static_cast<int>(relative_pose::InlierSet(data, m.E).size());
  out->rot_err_deg = truth ? RotationErrorDeg(m.R, truth->R) : kNaN;
  out->trans_err = truth ? AngleDeg(m.t, truth->t) : kNaN;
}

void ScoreSimilarity(const similarity::SimilarityData& data, const similarity::SimilarityModel& m,
                     const std::optional<similarity::SimilarityModel>& truth, MethodOutcome* out) {
  out->inliers = static_cast<int>(similarity::InlierSet(data, m).size());
  out->rot_err_deg = truth ? RotationErrorDeg(m.R, truth->R) : kNaN;
  out->trans_err = truth ? (m.t - truth->t).norm() : kNaN;
}

template <class Model, class Data, class Truth, class Score>
MethodOutcome FromPeer(const std::string& method, const PeerResult<Model>& p, const Data& data,
                       const Truth& truth, Score score) {
  if (!p.ok) return FailedOutcome(method, "failed", p.message, p.time_s);
  MethodOutcome m;
  m.method = method;
  m.ok = true;
  m.status = "ok";
  m.time_s = p.time_s;
  m.iterations = p.iterations;
  m.iteration_cap = p.iteration_cap;
  score(data, p.model, truth, &m);
  return m;
}

/// certigeo's own outcome; its model is rescored with InlierSet like every other method (and
/// a disagreement with its own inlier count is flagged in the message).
template <class Result, class Model, class Data, class Truth, class Score>
MethodOutcome FromCertigeo(const Result& r, const Model& model, const Data& data,
                           const Truth& truth, Score score) {
  if (r.status == "invalid_input") {
    MethodOutcome m = FailedOutcome("certigeo", r.status, r.message, r.time_s);
    m.upper_bound = r.upper_bound;
    m.nodes = r.nodes;
    return m;
  }
  MethodOutcome m;
  m.method = "certigeo";
  m.ok = true;
  m.status = r.status;
  m.certified = r.status == "optimal";
  m.upper_bound = r.upper_bound;
  m.time_s = r.time_s;
  m.nodes = r.nodes;
  m.message = r.message;
  score(data, model, truth, &m);
  if (m.inliers != r.num_inliers) {
    m.message = "InlierSet(model) = " + std::to_string(m.inliers) + " but the solver reported " +
                std::to_string(r.num_inliers) + (r.message.empty() ? "" : "; " + r.message);
  }
  return m;
}

}  // namespace

int TrialOutcome::BestPeerInliers() const {
  int best = 0;
  for (std::size_t k = 1; k < methods.size(); ++k) best = std::max(best, methods[k].inliers);
  return best;
}

int TrialOutcome::BestPeerInliersInDomain() const {
  int best = 0;
  for (std::size_t k = 1; k < methods.size(); ++k)
    if (!methods[k].outside_certified_domain) best = std::max(best, methods[k].inliers);
  return best;
}

const char* TranslationErrorName(const std::string& problem) {
  if (problem == "absolute_pose") return "camera centre error";
  if (problem == "relative_pose") return "translation angle (deg)";
  return "translation error";
}

TrialOutcome CompareAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                 const std::optional<absolute_pose::PoseModel>& truth,
                                 const CertigeoRunOptions& cg, const PeerOptions& peers) {
  TrialOutcome t;
  t.problem = "absolute_pose";
  t.n = data.size();
  absolute_pose::SolveOptions o;
  o.time_limit_s = cg.time_limit_s;
  o.num_threads = cg.threads;
  o.seed = cg.seed;
  const absolute_pose::SolveResult r = absolute_pose::SolveAbsolutePose(data, o);
  t.methods.push_back(FromCertigeo(r, r.model, data, truth, ScoreAbsolute));
  const AbsolutePeerResult peers_out[2] = {OpengvAbsolutePose(data, peers),
                                            OpencvAbsolutePose(data, peers)};
  const char* names[2] = {"opengv", "opencv"};
  for (int k = 0; k < 2; ++k) {
    MethodOutcome m = FromPeer(names[k], peers_out[k], data, truth, ScoreAbsolute);
    // The certificate covers camera centres in r.domain only (absolute_pose.h).
    if (peers_out[k].ok && r.domain.radius > 0.0) {
      const Eigen::Vector3d C = -peers_out[k].model.R.transpose() * peers_out[k].model.t;
      m.outside_certified_domain = (C - r.domain.center).norm() > r.domain.radius;
    }
    t.methods.push_back(m);
  }
  return t;
}

TrialOutcome CompareRelativePose(const relative_pose::RelativePoseData& data,
                                 const std::optional<relative_pose::RelativePoseModel>& truth,
                                 const CertigeoRunOptions& cg, const PeerOptions& peers) {
  TrialOutcome t;
  t.problem = "relative_pose";
  t.n = data.size();
  relative_pose::SolveOptions o;
  o.time_limit_s = cg.time_limit_s;
  o.num_threads = cg.threads;
  o.seed = cg.seed;
  const relative_pose::SolveResult r = relative_pose::SolveRelativePose(data, o);
  t.methods.push_back(FromCertigeo(r, r.model, data, truth, ScoreRelative));
  t.methods.push_back(FromPeer("opengv", OpengvRelativePose(data, peers), data, truth, ScoreRelative));
  t.methods.push_back(FromPeer("opencv", OpencvRelativePose(data, peers), data, truth, ScoreRelative));
  return t;
}

TrialOutcome CompareSimilarity(const similarity::SimilarityData& data,
                               const std::optional<similarity::SimilarityModel>& truth,
                               const CertigeoRunOptions& cg, const PeerOptions& peers) {
  TrialOutcome t;
  t.problem = "similarity";
  t.n = data.size();
  similarity::SolveOptions o;
  o.time_limit_s = cg.time_limit_s;
  o.num_threads = cg.threads;
  o.seed = cg.seed;
  const similarity::SolveResult r = similarity::SolveSimilarity(data, o);
  t.methods.push_back(FromCertigeo(r, r.model, data, truth, ScoreSimilarity));
  t.methods.push_back(FromPeer("opengv", OpengvSimilarity(data, peers), data, truth, ScoreSimilarity));
  return t;
}

}  // namespace certigeo::bench
