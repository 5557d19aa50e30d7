// certigeo compare — OpenGV RANSAC peers (OpenGV 1.0, Debian build; see
// ../shared/notes/dependencies.md section 4 for its conventions).
//
//   absolute pose: AbsolutePoseSacProblem::KNEIP (P3P, sample size 4), then
//                  optimizeModelCoefficients (nonlinear refinement) on the inliers;
//   relative pose: CentralRelativePoseSacProblem::STEWENIUS (5 point, sample size 8), then
//                  optimizeModelCoefficients on the inliers;
//   similarity:    a custom SampleConsensusProblem (OpenGV has no Sim(3)): Eigen::umeyama with
//                  scale on 3-point samples, models outside the module's scale range rejected,
//                  refit on the inliers.
// Every peer runs with randomSeed = false (OpenGV's fixed seed), the iteration cap sized by
// PeerOptions, thresholds from bench/compare_thresholds.h, and returns the better of the raw
// RANSAC model and the refined one under the module's InlierSet (refinement may lose inliers).
#pragma once

#include "bench/compare_peer.h"

namespace certigeo::bench {

AbsolutePeerResult OpengvAbsolutePose(const absolute_pose::AbsolutePoseData& data,
                                      const PeerOptions& options);
RelativePeerResult OpengvRelativePose(const relative_pose::RelativePoseData& data,
                                      const PeerOptions& options);
SimilarityPeerResult OpengvSimilarity(const similarity::SimilarityData& data,
                                      const PeerOptions& options);

}  // namespace certigeo::bench
