// libFuzzer harness: similarity problem JSON (ParseSimilarityJson), and on small valid problems
// the full solve path (SolveSimilarity, one thread, 1 s limit).
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  certigeo::similarity::SimilarityData problem;
  std::string why;
  if (!certigeo::similarity::ParseSimilarityJson(j, &problem, &why)) return 0;
  if (!problem.Validate(&why) || problem.size() > 12) return 0;
  certigeo::similarity::SolveOptions options;
  options.num_threads = 1;
  options.time_limit_s = 1.0;
  certigeo::similarity::SolveResult result = certigeo::similarity::SolveSimilarity(problem, options);
  (void)certigeo::similarity::ResultToJson(problem, result).dump();
  return 0;
}
