// {"kind": "similarity", ...}: problems/similarity (docs/similarity.md).
#include <string>

#include "api/kinds.h"
#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"
#include "sdp/sdpa_io.h"

namespace certigeo::api::internal {

SolveResponse SolveSimilarityKind(const nlohmann::json& problem, const SolveRequest& request) {
  similarity::SimilarityData data;
  std::string why;
  if (!similarity::ParseSimilarityJson(problem, &data, &why)) return Rejected(why);
  similarity::SolveOptions options;
  options.time_limit_s = request.time_limit_s;
  options.num_threads = request.threads;
  options.seed = request.seed;
  options.module.relaxation.use_lmi = !request.no_lmi;
  options.module.use_scale_bounds = !request.no_scale_bounds;
  if (request.formulation == "faithful") {
    options.module.relaxation.formulation = similarity::Formulation::Faithful;
  }
  if (!request.export_sdpa.empty()) {
    const similarity::SimilarityModule module(data, options.module);
    if (!sdp::WriteSdpa(module.RootRelaxation(), request.export_sdpa, &why)) {
      return Rejected(std::string("cannot write ") + request.export_sdpa + ": " + why);
    }
  }
  const similarity::SolveResult result = similarity::SolveSimilarity(data, options);
  SolveResponse r;
  r.result = similarity::ResultToJson(data, result);
  r.outcome = result.status == "optimal" ? Outcome::Certified : Outcome::Uncertified;
  return r;
}

}  // namespace certigeo::api::internal
