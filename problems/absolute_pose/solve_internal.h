// certigeo::absolute_pose — pieces of SolveAbsolutePose shared with the CLI (--export-sdpa) and
// the tests.
#pragma once

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/incumbent_search.h"
#include "problems/absolute_pose/pose_module.h"

namespace certigeo::absolute_pose {

/// The certificate's domain: camera_center_box's ball when given, else DefaultDomain around
/// the RANSAC camera centre (`ransac` may be null).
CameraCenterBall ChooseDomain(const AbsolutePoseData& data, const Candidate* ransac);

/// The module settings SolveAbsolutePose uses for `options`.
ModuleOptions ToModuleOptions(const SolveOptions& options);

}  // namespace certigeo::absolute_pose
