// {"kind": "relative_pose", ...}: problems/relative_pose (docs/relative_pose.md).
#include <string>

#include "api/kinds.h"
#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/relative_pose_json.h"

namespace certigeo::api::internal {

SolveResponse SolveRelativePoseKind(const nlohmann::json& problem, const SolveRequest& request) {
  relative_pose::RelativePoseData data;
  std::string why;
  if (!relative_pose::ParseRelativePoseJson(problem, &data, &why)) return Rejected(why);
  // Its certificate comes from the epipole search, not an SDP: the SDP options of the
  // other consensus kinds have no meaning here.
  if (request.no_lmi || request.formulation != "per_point" || !request.export_sdpa.empty()) {
    return Rejected(
        "relative_pose does not support --no-lmi, --formulation or --export-sdpa (its bound is "
        "a branch and bound over the epipoles, not an SDP)");
  }
  relative_pose::SolveOptions options;
  options.time_limit_s = request.time_limit_s;
  options.num_threads = request.threads;
  options.seed = request.seed;
  const relative_pose::SolveResult result = relative_pose::SolveRelativePose(data, options);
  nlohmann::json out = relative_pose::ResultToJson(data, result);
  if (result.status == "invalid_input") return Rejected(result.message, std::move(out));
  SolveResponse r;
  r.result = std::move(out);
  r.outcome = result.status == "optimal" ? Outcome::Certified : Outcome::Uncertified;
  return r;
}

}  // namespace certigeo::api::internal
