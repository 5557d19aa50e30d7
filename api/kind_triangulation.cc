// {"kind": "triangulation", ...}: problems/triangulation (docs/triangulation.md).
#include <string>

#include "api/kinds.h"
#include "problems/triangulation/triangulation.h"
#include "problems/triangulation/triangulation_json.h"
#include "sdp/sdpa_io.h"

namespace certigeo::api::internal {

SolveResponse SolveTriangulationKind(const nlohmann::json& problem, const SolveRequest& request) {
  triangulation::TriangulationProblem p;
  std::string why;
  if (!triangulation::ParseTriangulationJson(problem, &p, &why)) return Rejected(why);
  if (request.no_lmi || request.formulation != "per_point") {
    return Rejected("triangulation does not support --no-lmi or --formulation");
  }
  double scale = 0.0;  // px^2 per unit of the exported SDP's objective
  if (!request.export_sdpa.empty()) {
    // The relaxation Triangulate() starts with (auto: RT), in its scaled units.
    const triangulation::Relaxation relaxation =
        p.relaxation == triangulation::Relaxation::Auto ? triangulation::Relaxation::RT
                                                        : p.relaxation;
    const sdp::ConicProblem sdp = triangulation::BuildRelaxationSdp(p, relaxation, &scale);
    if (!sdp::WriteSdpa(sdp, request.export_sdpa, &why)) {
      return Rejected(std::string("cannot write ") + request.export_sdpa + ": " + why);
    }
  }
  triangulation::SolveOptions options;
  options.time_limit_s = request.time_limit_s;
  options.sdp_threads = request.threads;  // batch: 1 unless --solver-threads says otherwise
  const triangulation::TriangulationResult result = triangulation::Triangulate(p, options);
  nlohmann::json out = triangulation::ResultToJson(result);
  if (scale > 0) out["sdp_objective_scale"] = scale;
  if (result.status == "invalid_input") return Rejected(result.message, std::move(out));
  SolveResponse r;
  r.result = std::move(out);
  r.outcome = result.certified ? Outcome::Certified : Outcome::Uncertified;
  return r;
}

}  // namespace certigeo::api::internal
