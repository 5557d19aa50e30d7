// certigeo compare — OpenCV 4.6 RANSAC peers.
//
//   absolute pose: cv::solvePnPRansac with SOLVEPNP_P3P (sample size 4; reprojection
//                  threshold = epsilon pixels), then cv::solvePnPRefineLM on its inliers;
//   relative pose: cv::findEssentialMat (RANSAC, 5-point, Sampson threshold from
//                  bench/compare_thresholds.h) on points normalized with K1 / K2 (so the two
//                  views may have different intrinsics), then cv::recoverPose (cheirality);
//                  no refinement beyond what findEssentialMat does.
// OpenCV's RANSAC uses a fixed internal seed.  The PnP peer returns the better of the raw and
// the refined model under the module's InlierSet.  OpenCV has no 3-D similarity RANSAC peer.
#pragma once

#include "bench/compare_peer.h"

namespace certigeo::bench {

AbsolutePeerResult OpencvAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                      const PeerOptions& options);
RelativePeerResult OpencvRelativePose(const relative_pose::RelativePoseData& data,
                                      const PeerOptions& options);

}  // namespace certigeo::bench
