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

/// The `--grid sweep` options shared by the pose benches: --ns, --outlier-ratios, --plot.
inline void AddPoseSweepOptions(CLI::App* cmd, std::vector<int>* ns, std::vector<double>* ratios,
                                std::string* plot) {
  cmd->add_option("--ns", *ns, "--grid sweep: numbers of correspondences")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--outlier-ratios", *ratios, "--grid sweep: outlier ratios (0..0.9)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--plot", *plot,
                  "write the median time vs N (one line per outlier ratio) as SVG to this file");
}

/// Checks those options (N in min_n..2000, ratios in [0, 0.9]); prints "<command>: ..." and
/// returns false when one is out of range.
inline bool CheckPoseSweep(const char* command, const std::vector<int>& ns, int min_n,
                           const std::vector<double>& ratios) {
  for (int n : ns)
    if (n < min_n || n > 2000) {
      std::cerr << command << ": --ns must be in " << min_n << "..2000\n";
      return false;
    }
  for (double r : ratios)
    if (!(r >= 0.0 && r <= 0.9)) {
      std::cerr << command << ": --outlier-ratios must be in [0, 0.9]\n";
      return false;
    }
  return true;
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
