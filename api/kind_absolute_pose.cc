// {"kind": "absolute_pose", ...}: problems/absolute_pose (docs/absolute_pose.md).
#include <string>

#include "api/kinds.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/absolute_pose_json.h"
#include "problems/absolute_pose/pose_module.h"
#include "problems/absolute_pose/solve_internal.h"
#include "sdp/sdpa_io.h"

namespace certigeo::api::internal {

SolveResponse SolveAbsolutePoseKind(const nlohmann::json& problem, const SolveRequest& request) {
  absolute_pose::AbsolutePoseData data;
  std::string why;
  if (!absolute_pose::ParseAbsolutePoseJson(problem, &data, &why)) return Rejected(why);
  absolute_pose::SolveOptions options;
  options.time_limit_s = request.time_limit_s;
  options.num_threads = request.threads;
  options.seed = request.seed;
  options.use_lmi = !request.no_lmi;
  options.faithful = request.formulation == "faithful";
  const absolute_pose::SolveResult result = absolute_pose::SolveAbsolutePose(data, options);
  if (result.status == "invalid_input") return Rejected(result.message);
  if (!request.export_sdpa.empty()) {
    // The root relaxation over the camera-centre domain the solve used.
    const absolute_pose::PoseModule module(data, result.domain,
                                           absolute_pose::ToModuleOptions(options));
    if (!sdp::WriteSdpa(module.RootRelaxation(), request.export_sdpa, &why)) {
      return Rejected(std::string("cannot write ") + request.export_sdpa + ": " + why);
    }
  }
  SolveResponse r;
  r.result = absolute_pose::ResultToJson(data, result);
  r.outcome = result.status == "optimal" ? Outcome::Certified : Outcome::Uncertified;
  return r;
}

}  // namespace certigeo::api::internal
