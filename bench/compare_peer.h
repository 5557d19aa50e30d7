// certigeo compare — what every RANSAC peer (bench/opengv_peers.h, bench/opencv_peers.h) takes
// and returns.  Models are always in the certigeo module's convention (absolute pose
// world-to-camera; relative pose X2 = R X1 + t with |t| = 1; similarity v = s R u + t).
#pragma once

#include <chrono>
#include <string>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/relative_pose/relative_pose.h"
#include "problems/similarity/similarity_data.h"

namespace certigeo::bench {

struct PeerOptions {
  /// The inlier ratio the iteration cap is sized for (log(1-p)/log(1-w^s), true sample size).
  /// Synthetic sweeps pass the planted ratio; real data a conservative guess.
  double expected_inlier_ratio = 0.5;
  double probability = 0.99;   ///< RANSAC confidence (adaptive stopping and the cap)
  int min_iterations = 1000;   ///< the cap is never below the libraries' default
  int max_iterations = 2000000;
};

/// One peer run.  `ok` false means the library returned no model (then the model is unset and
/// the method scores 0 inliers).
template <class Model>
struct PeerResult {
  bool ok = false;
  Model model;
  int iterations = 0;      ///< RANSAC iterations actually run
  int iteration_cap = 0;   ///< the cap it was given
  double time_s = 0.0;     ///< wall time of the whole call (conversion, RANSAC, refinement)
  std::string message;
};

using AbsolutePeerResult = PeerResult<absolute_pose::PoseModel>;
using RelativePeerResult = PeerResult<relative_pose::RelativePoseModel>;
using SimilarityPeerResult = PeerResult<similarity::SimilarityModel>;

/// Wall seconds since t0 (a peer's time_s).
inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// E = [t]x R.
Eigen::Matrix3d EssentialFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

}  // namespace certigeo::bench
