// Tallies of `certigeo bench stress` and the registry of per-module stress runs, so that each
// problem module adds its own stress file (tools/stress_<module>.cc) without editing a list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace certigeo::cli {

class StressTally {
 public:
  explicit StressTally(std::string module) : module_(std::move(module)) {}

  /// One solved problem; `certified` if it claimed a certified result.
  void Count(bool certified) {
    ++problems_;
    if (certified) ++certified_;
  }
  /// Input the module rejected as invalid (random generators may produce degenerate input).
  void Rejected() { ++rejected_; }
  /// A certified claim that an independent check examined.
  void CrossChecked() { ++cross_checked_; }
  /// A certified claim refuted by an independent check (kept: the first few messages).
  void Contradiction(const std::string& what) {
    ++contradictions_;
    if (examples_.size() < 5) examples_.push_back(what);
  }

  const std::string& module() const { return module_; }
  int problems() const { return problems_; }
  int certified() const { return certified_; }
  int rejected() const { return rejected_; }
  int cross_checked() const { return cross_checked_; }
  int contradictions() const { return contradictions_; }
  const std::vector<std::string>& examples() const { return examples_; }

 private:
  std::string module_;
  int problems_ = 0, certified_ = 0, rejected_ = 0, cross_checked_ = 0, contradictions_ = 0;
  std::vector<std::string> examples_;
};

/// A module's stress run: `count` random problems from `seed`.
struct StressModule {
  std::string name;
  StressTally (*run)(int count, std::uint64_t seed);
};
/// Registers a module's stress run (returns true, for a static initializer).
bool RegisterStressModule(const StressModule& module);
const std::vector<StressModule>& ExtraStressModules();

/// Prints a table (or JSON) of the tallies; returns 0 when there is no contradiction, else 1.
int PrintStressReport(const std::vector<StressTally>& tallies, double wall_s, bool json);

}  // namespace certigeo::cli
