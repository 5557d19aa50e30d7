#include "bench/opencv_peers.h"

#include <chrono>
#include <vector>

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "bench/compare_thresholds.h"

namespace certigeo::bench {

namespace {

using Clock = std::chrono::steady_clock;

absolute_pose::PoseModel FromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat Rcv;
  cv::Rodrigues(rvec, Rcv);
  absolute_pose::PoseModel m;
  cv::cv2eigen(Rcv, m.R);
  cv::cv2eigen(tvec.reshape(1, 3), m.t);
  return m;
}

/// K^-1 [u v 1], dehomogenized (OpenCV's essential-matrix code wants z = 1 points).
std::vector<cv::Point2d> Normalized(const std::vector<Eigen::Vector2d>& px, const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d Kinv = K.inverse();
  std::vector<cv::Point2d> out;
  out.reserve(px.size());
  for (const auto& x : px) {
    const Eigen::Vector3d n = Kinv * Eigen::Vector3d(x.x(), x.y(), 1.0);
    out.emplace_back(n.x() / n.z(), n.y() / n.z());
  }
  return out;
}

}  // namespace

AbsolutePeerResult OpencvAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                      const PeerOptions& options) {
  AbsolutePeerResult r;
  const auto t0 = Clock::now();
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (int i = 0; i < data.size(); ++i) {
    const auto& X = data.points[static_cast<std::size_t>(i)];
    const auto& x = data.pixels[static_cast<std::size_t>(i)];
    obj.emplace_back(X.x(), X.y(), X.z());
    img.emplace_back(x.x(), x.y());
  }
  cv::Mat K;
  cv::eigen2cv(data.K, K);
  r.iteration_cap = RansacTrialsNeeded(options.expected_inlier_ratio, 4, options.probability,
                                       options.min_iterations, options.max_iterations);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool ok = false;
  try {
    ok = cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, r.iteration_cap,
                            static_cast<float>(data.epsilon), options.probability, inliers,
                            cv::SOLVEPNP_P3P);
  } catch (const cv::Exception& e) {
    r.message = std::string("cv::solvePnPRansac: ") + e.what();
  }
  if (!ok || rvec.empty()) {
    if (r.message.empty()) r.message = "cv::solvePnPRansac found no model";
    r.time_s = SecondsSince(t0);
    return r;
  }
  const absolute_pose::PoseModel raw = FromRvecTvec(rvec, tvec);
  r.model = raw;
  r.ok = true;
  if (inliers.size() >= 4) {
    std::vector<cv::Point3d> oi;
    std::vector<cv::Point2d> ii;
    for (int i : inliers) {
      oi.push_back(obj[static_cast<std::size_t>(i)]);
      ii.push_back(img[static_cast<std::size_t>(i)]);
    }
    cv::Mat rr = rvec.clone(), tr = tvec.clone();
    try {
      cv::solvePnPRefineLM(oi, ii, K, cv::noArray(), rr, tr);
      const absolute_pose::PoseModel m = FromRvecTvec(rr, tr);
      if (m.R.allFinite() && m.t.allFinite() &&
          absolute_pose::InlierSet(data, m).size() >= absolute_pose::InlierSet(data, raw).size())
        r.model = m;
    } catch (const cv::Exception&) {
      // keep the RANSAC model
    }
  }
  r.time_s = SecondsSince(t0);
  return r;
}

RelativePeerResult OpencvRelativePose(const relative_pose::RelativePoseData& data,
                                      const PeerOptions& options) {
  RelativePeerResult r;
  const auto t0 = Clock::now();
  const std::vector<cv::Point2d> n1 = Normalized(data.pixels1, data.K1);
  const std::vector<cv::Point2d> n2 = Normalized(data.pixels2, data.K2);
  r.iteration_cap = RansacTrialsNeeded(options.expected_inlier_ratio, 5, options.probability,
                                       options.min_iterations, options.max_iterations);
  const cv::Mat I = cv::Mat::eye(3, 3, CV_64F);
  try {
    cv::Mat mask;
    const cv::Mat E = cv::findEssentialMat(n1, n2, I, cv::RANSAC, options.probability,
                                           OpencvSampsonThresholdNormalized(data.epsilon),
                                           r.iteration_cap, mask);
    if (E.rows < 3 || E.cols != 3) {
      r.message = "cv::findEssentialMat found no model";
      r.time_s = SecondsSince(t0);
      return r;
    }
    // Several solutions come stacked; the first is the one RANSAC scored best.
    const cv::Mat E0 = E.rowRange(0, 3).clone();
    cv::Mat Rcv, tcv;
    cv::recoverPose(E0, n1, n2, I, Rcv, tcv, mask);
    relative_pose::RelativePoseModel m;
    cv::cv2eigen(Rcv, m.R);
    Eigen::Vector3d t;
    cv::cv2eigen(tcv.reshape(1, 3), t);
    if (!(t.norm() > 0.0) || !m.R.allFinite()) {
      r.message = "cv::recoverPose returned no pose";
      r.time_s = SecondsSince(t0);
      return r;
    }
    m.t = t.normalized();
    m.E = EssentialFromPose(m.R, m.t);
    r.model = m;
    r.ok = true;
  } catch (const cv::Exception& e) {
    r.message = std::string("OpenCV: ") + e.what();
  }
  r.time_s = SecondsSince(t0);
  return r;
}

}  // namespace certigeo::bench
