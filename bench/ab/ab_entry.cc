// certigeo A/B timing (scripts/ab_sdp.sh): the entry point of one build of sdp/.  The script
// compiles this file with sdp/*.cc and bench/sdp_generators.cc of one source tree into a shared
// library with hidden symbols, so two trees (a git ref and the working tree) load into one
// process side by side and take turns on the same problem within milliseconds.  On 2-core VMs
// whose speed drifts by up to 1.7x from minute to minute, that is the only way to see a 2%
// change: separate runs, even alternated, mostly measure the host.
#include <chrono>
#include <string>

#include "bench/sdp_generators.h"
#include "sdp/solver.h"

namespace {

// The generated problems of `certigeo bench sdp`, by the names its table uses.
bool MakeProblem(const std::string& name, certigeo::sdp::ConicProblem* p) {
  using namespace certigeo::bench;
  if (name == "rand22") *p = MakeRandomStandardSdp(22, 43, 3, 22);
  else if (name == "rand22d") *p = MakeDenseStandardSdp(22, 43, 122);
  else if (name == "rand88") *p = MakeRandomStandardSdp(88, 3000, 3, 88);
  else if (name == "orbsoc50") *p = MakeOrbitopeFit(50, false, 1050);
  else if (name == "orblmi50") *p = MakeOrbitopeFit(50, true, 1050);
  else if (name == "trivial1x1") *p = MakeTrivialSdp();
  else return false;
  return true;
}

}  // namespace

/// Solves problem `name` `count` times with default settings (one-shot sdp::Solve, as the
/// bench does) and returns the mean seconds per solve; *iterations gets the last solve's
/// iteration count and *objective its primal objective, so the caller can tell whether both
/// builds follow the same path.  Returns a negative time for an unknown name.
extern "C" __attribute__((visibility("default"))) double certigeo_ab_run(const char* name,
                                                                         int count,
                                                                         int* iterations,
                                                                         double* objective) {
  static std::string cached_name;
  static certigeo::sdp::ConicProblem problem;
  if (cached_name != name) {
    if (!MakeProblem(name, &problem)) return -1.0;
    cached_name = name;
  }
  const certigeo::sdp::Settings settings;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < count; ++r) {
    const certigeo::sdp::Solution sol = certigeo::sdp::Solve(problem, settings);
    *iterations = sol.iterations;
    *objective = sol.cert.primal_obj;
  }
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / count;
}
