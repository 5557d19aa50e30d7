// libFuzzer harness: the problem-file parsers of absolute pose, relative pose and
// triangulation (each with its Validate), and on small valid triangulation problems the solve
// path (fast at <= 4 views).  The consensus pose solves are left out: their searches are
// budgeted in seconds, too slow for fuzzing throughput.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "problems/absolute_pose/absolute_pose_json.h"
#include "problems/relative_pose/relative_pose_json.h"
#include "problems/triangulation/triangulation_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  std::string why;
  certigeo::absolute_pose::AbsolutePoseData abs;
  if (certigeo::absolute_pose::ParseAbsolutePoseJson(j, &abs, &why)) (void)abs.Validate(&why);
  certigeo::relative_pose::RelativePoseData rel;
  if (certigeo::relative_pose::ParseRelativePoseJson(j, &rel, &why)) (void)rel.Validate(&why);
  certigeo::triangulation::TriangulationProblem tri;
  if (certigeo::triangulation::ParseTriangulationJson(j, &tri, &why) && tri.Validate(&why) &&
      tri.size() <= 4) {
    certigeo::triangulation::SolveOptions options;
    options.time_limit_s = 1.0;
    (void)certigeo::triangulation::Triangulate(tri, options);
  }
  return 0;
}
