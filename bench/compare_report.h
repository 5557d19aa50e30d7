// certigeo compare — aggregation of TrialOutcomes and the report formats (Markdown, CSV, SVG
// plot, JSON).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/compare_trial.h"

namespace certigeo::bench {

/// One method over a group of trials (same problem, label and nominal outlier ratio).
struct MethodSummary {
  std::string problem, label, method;
  double outlier_ratio = 0.0;
  int trials = 0;
  int n = 0;
  double mean_planted = 0.0;    ///< NaN when unknown
  double mean_inliers = 0.0;
  int failures = 0;             ///< no model returned
  int certified = 0;            ///< certigeo only
  double median_rot_err_deg = 0.0, median_trans_err = 0.0, median_time_s = 0.0;
  // Against certigeo on the same trials (peers only):
  int more_than_certified = 0;  ///< peer > certigeo and certigeo certified: a bug
  int more_than_uncertified = 0;///< peer > certigeo, certigeo not certified
  int more_outside_domain = 0;  ///< peer > certified certigeo with a model outside the
                                ///< certified domain (absolute pose camera-centre ball)
  int fewer = 0;                ///< peer < certigeo
};

/// Groups by (problem, label, outlier ratio) in order of first appearance, one summary per
/// method in the order the trials list them.
std::vector<MethodSummary> Summarize(const std::vector<TrialOutcome>& trials);

/// Trials where a certified certigeo result has fewer inliers than some peer whose model lies
/// in the certified domain (must be none).
std::vector<const TrialOutcome*> CertifiedBelowPeer(const std::vector<TrialOutcome>& trials);

/// Markdown tables, one per (problem, label) group, rows per outlier ratio and method.
std::string SummaryMarkdown(const std::vector<MethodSummary>& rows);
/// Markdown: one row per real-data instance, all methods side by side.
std::string InstanceMarkdown(const std::vector<TrialOutcome>& trials);
/// One CSV row per (trial, method), with a header line.
std::string TrialsCsv(const std::vector<TrialOutcome>& trials);
nlohmann::json TrialsJson(const std::vector<TrialOutcome>& trials,
                          const std::vector<MethodSummary>& rows);
/// Mean inliers vs outlier ratio, one series per (problem, method), plus the planted counts.
std::string InliersPlotSvg(const std::vector<MethodSummary>& rows);

}  // namespace certigeo::bench
