#include "tools/stress_tally.h"

#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

namespace certigeo::cli {

namespace {
std::vector<StressModule>& MutableModules() {
  static std::vector<StressModule> modules;
  return modules;
}
}  // namespace

bool RegisterStressModule(const StressModule& module) {
  MutableModules().push_back(module);
  return true;
}

const std::vector<StressModule>& ExtraStressModules() { return MutableModules(); }

int PrintStressReport(const std::vector<StressTally>& tallies, double wall_s, bool json) {
  int contradictions = 0, problems = 0;
  for (const StressTally& t : tallies) {
    contradictions += t.contradictions();
    problems += t.problems();
  }
  if (json) {
    nlohmann::json j;
    j["problems"] = problems;
    j["contradictions"] = contradictions;
    j["wall_s"] = wall_s;
    for (const StressTally& t : tallies) {
      j["modules"].push_back({{"module", t.module()},
                              {"problems", t.problems()},
                              {"certified", t.certified()},
                              {"rejected", t.rejected()},
                              {"cross_checked", t.cross_checked()},
                              {"contradictions", t.contradictions()},
                              {"examples", t.examples()}});
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "| module | problems | certified claims | cross-checked | rejected input | "
                 "contradictions |\n|---|---|---|---|---|---|\n";
    for (const StressTally& t : tallies) {
      std::cout << "| " << t.module() << " | " << t.problems() << " | " << t.certified() << " | "
                << t.cross_checked() << " | " << t.rejected() << " | " << t.contradictions()
                << " |\n";
    }
    std::cout << "\n" << problems << " problems, " << contradictions << " contradictions, "
              << std::fixed << std::setprecision(1) << wall_s << " s\n";
    for (const StressTally& t : tallies) {
      for (const std::string& e : t.examples()) std::cout << "  " << t.module() << ": " << e << "\n";
    }
  }
  return contradictions == 0 ? 0 : 1;
}

}  // namespace certigeo::cli
