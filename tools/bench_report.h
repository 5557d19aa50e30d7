// certigeo CLI — helpers shared by the `bench` subcommands.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/commands.h"

namespace certigeo::cli {

/// Median of the values (NaN when empty).  Machines here are noisy: benchmarks quote medians.
inline double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Prints the report (JSON or Markdown) and writes the Markdown to `out_path` when given.
/// Returns kExitBadInput when the file cannot be written, else `exit_code`.
inline int EmitBenchReport(const std::string& markdown, const nlohmann::json& json, bool as_json,
                           const std::string& out_path, const char* command, int exit_code) {
  if (as_json) {
    std::cout << json.dump(2) << "\n";
  } else {
    std::cout << markdown;
  }
  if (!out_path.empty()) {
    std::ofstream out(out_path);
    out << markdown;
    if (!out) {
      std::cerr << command << ": cannot write " << out_path << "\n";
      return kExitBadInput;
    }
  }
  return exit_code;
}

}  // namespace certigeo::cli
