#include "bench/compare_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "tools/bench_report.h"
#include "tools/json_util.h"
#include "tools/svg_plot.h"

namespace certigeo::bench {

namespace {

using cli::Median;

std::string Fmt(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string FmtTime(double s) {
  if (!std::isfinite(s)) return "-";
  if (s < 0.01) return Fmt(s * 1e3, "%.2f ms");
  if (s < 1.0) return Fmt(s * 1e3, "%.0f ms");
  return Fmt(s, "%.2f s");
}

std::string ShortProblem(const std::string& p) {
  if (p == "absolute_pose") return "abs";
  if (p == "relative_pose") return "rel";
  return "sim";
}

/// Median of the finite values (NaN when none).
double FiniteMedian(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  return Median(f);
}

struct GroupKey {
  std::string problem, label;
  double ratio;
  bool operator==(const GroupKey& o) const {
    return problem == o.problem && label == o.label && std::abs(ratio - o.ratio) < 1e-9;
  }
};

}  // namespace

std::vector<MethodSummary> Summarize(const std::vector<TrialOutcome>& trials) {
  std::vector<GroupKey> keys;
  std::vector<std::vector<const TrialOutcome*>> groups;
  for (const auto& t : trials) {
    const GroupKey k{t.problem, t.label, t.outlier_ratio};
    auto it = std::find(keys.begin(), keys.end(), k);
    if (it == keys.end()) {
      keys.push_back(k);
      groups.emplace_back();
      it = keys.end() - 1;
    }
    groups[static_cast<std::size_t>(it - keys.begin())].push_back(&t);
  }
  std::vector<MethodSummary> rows;
  for (std::size_t g = 0; g < keys.size(); ++g) {
    const auto& members = groups[g];
    const std::size_t num_methods = members.front()->methods.size();
    for (std::size_t m = 0; m < num_methods; ++m) {
      MethodSummary s;
      s.problem = keys[g].problem;
      s.label = keys[g].label;
      s.outlier_ratio = keys[g].ratio;
      s.method = members.front()->methods[m].method;
      std::vector<double> rot, trans, time;
      double inl = 0.0, planted = 0.0;
      bool planted_known = true;
      for (const TrialOutcome* t : members) {
        if (m >= t->methods.size()) continue;
        const MethodOutcome& o = t->methods[m];
        ++s.trials;
        s.n = t->n;
        inl += o.inliers;
        if (t->planted_inliers < 0) planted_known = false;
        planted += t->planted_inliers;
        if (!o.ok) ++s.failures;
        if (o.certified) ++s.certified;
        rot.push_back(o.rot_err_deg);
        trans.push_back(o.trans_err);
        time.push_back(o.time_s);
        if (m > 0) {
          const MethodOutcome& cg = t->Certigeo();
          if (o.inliers > cg.inliers) {
            if (!cg.certified) ++s.more_than_uncertified;
            else if (o.outside_certified_domain) ++s.more_outside_domain;
            else ++s.more_than_certified;
          } else if (o.inliers < cg.inliers) {
            ++s.fewer;
          }
        }
      }
      if (s.trials == 0) continue;
      s.mean_inliers = inl / s.trials;
      s.mean_planted = planted_known ? planted / s.trials : std::nan("");
      s.median_rot_err_deg = FiniteMedian(rot);
      s.median_trans_err = FiniteMedian(trans);
      s.median_time_s = Median(time);
      rows.push_back(s);
    }
  }
  return rows;
}

std::vector<const TrialOutcome*> CertifiedBelowPeer(const std::vector<TrialOutcome>& trials) {
  std::vector<const TrialOutcome*> bad;
  for (const auto& t : trials) {
    if (t.Certigeo().certified && t.BestPeerInliersInDomain() > t.Certigeo().inliers)
      bad.push_back(&t);
  }
  return bad;
}

std::string SummaryMarkdown(const std::vector<MethodSummary>& rows) {
  std::ostringstream md;
  std::string cur;
  for (const auto& s : rows) {
    const std::string group = s.problem + " / " + s.label;
    if (group != cur) {
      if (!cur.empty()) md << "\n";
      cur = group;
      md << "#### " << s.problem << " (" << s.label << ", n = " << s.n << ")\n\n"
         << "| outliers | method | trials | planted | mean inliers | certified | failed | peer > "
            "certigeo (certified / not certified / outside certified domain) | peer < certigeo | median rot err (deg) | "
            "median " << TranslationErrorName(s.problem) << " | median time |\n"
         << "|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
    }
    const bool peer = s.method != "certigeo";
    md << "| " << Fmt(100.0 * s.outlier_ratio, "%.0f%%") << " | " << s.method << " | "
       << s.trials << " | " << Fmt(s.mean_planted, "%.1f") << " | "
       << Fmt(s.mean_inliers, "%.2f") << " | "
       << (peer ? std::string("-") : std::to_string(s.certified) + "/" + std::to_string(s.trials))
       << " | " << s.failures << " | "
       << (peer ? std::to_string(s.more_than_certified) + " / " +
                      std::to_string(s.more_than_uncertified) + " / " +
                      std::to_string(s.more_outside_domain)
                : std::string("-"))
       << " | " << (peer ? std::to_string(s.fewer) : std::string("-")) << " | "
       << Fmt(s.median_rot_err_deg, "%.3f") << " | " << Fmt(s.median_trans_err, "%.4f") << " | "
       << FmtTime(s.median_time_s) << " |\n";
  }
  md << "\n";
  return md.str();
}

std::string InstanceMarkdown(const std::vector<TrialOutcome>& trials) {
  if (trials.empty()) return "";
  std::ostringstream md;
  const auto& first = trials.front();
  md << "| case | n | planted | ";
  for (const auto& m : first.methods) md << m.method << " inliers | ";
  md << "certigeo status (bound) | ";
  for (const auto& m : first.methods) md << m.method << " rot / trans err | ";
  for (const auto& m : first.methods) md << m.method << " time | ";
  md << "\n|---|--:|--:|";
  for (std::size_t k = 0; k < first.methods.size() * 3 + 1; ++k) md << "--:|";
  md << "\n";
  for (const auto& t : trials) {
    md << "| " << t.label << " | " << t.n << " | "
       << (t.planted_inliers >= 0 ? std::to_string(t.planted_inliers) : std::string("-")) << " | ";
    for (const auto& m : t.methods) md << (m.ok ? std::to_string(m.inliers) : "failed") << " | ";
    const auto& cg = t.Certigeo();
    md << cg.status << " (" << cg.upper_bound << ") | ";
    for (const auto& m : t.methods)
      md << Fmt(m.rot_err_deg, "%.3f") << " / " << Fmt(m.trans_err, "%.3f") << " | ";
    for (const auto& m : t.methods) md << FmtTime(m.time_s) << " | ";
    md << "\n";
  }
  md << "\n";
  return md.str();
}

std::string TrialsCsv(const std::vector<TrialOutcome>& trials) {
  std::ostringstream csv;
  csv << "problem,label,outlier_ratio,trial,seed,n,planted_inliers,method,status,certified,"
         "inliers,upper_bound,rot_err_deg,trans_err,time_s,iterations,iteration_cap,nodes,"
         "outside_certified_domain\n";
  char buf[64];
  auto num = [&buf](double v) -> std::string {
    if (!std::isfinite(v)) return "";
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
  };
  for (const auto& t : trials) {
    for (const auto& m : t.methods) {
      csv << t.problem << ",\"" << t.label << "\"," << num(t.outlier_ratio) << "," << t.trial << ","
          << t.seed << "," << t.n << "," << t.planted_inliers << "," << m.method << ","
          << m.status << "," << (m.certified ? 1 : 0) << "," << m.inliers << ","
          << m.upper_bound << "," << num(m.rot_err_deg) << "," << num(m.trans_err) << ","
          << num(m.time_s) << "," << m.iterations << "," << m.iteration_cap << "," << m.nodes
          << "," << (m.outside_certified_domain ? 1 : 0) << "\n";
    }
  }
  return csv.str();
}

nlohmann::json TrialsJson(const std::vector<TrialOutcome>& trials,
                          const std::vector<MethodSummary>& rows) {
  using cli::Number;
  nlohmann::json j;
  j["summary"] = nlohmann::json::array();
  for (const auto& s : rows) {
    j["summary"].push_back({{"problem", s.problem},
                            {"label", s.label},
                            {"method", s.method},
                            {"outlier_ratio", s.outlier_ratio},
                            {"trials", s.trials},
                            {"n", s.n},
                            {"mean_planted", Number(s.mean_planted)},
                            {"mean_inliers", Number(s.mean_inliers)},
                            {"failures", s.failures},
                            {"certified", s.certified},
                            {"median_rot_err_deg", Number(s.median_rot_err_deg)},
                            {"median_trans_err", Number(s.median_trans_err)},
                            {"median_time_s", Number(s.median_time_s)},
                            {"more_than_certified", s.more_than_certified},
                            {"more_than_uncertified", s.more_than_uncertified},
                            {"more_outside_certified_domain", s.more_outside_domain},
                            {"fewer", s.fewer}});
  }
  j["trials"] = nlohmann::json::array();
  for (const auto& t : trials) {
    nlohmann::json tj{{"problem", t.problem}, {"label", t.label},
                      {"outlier_ratio", t.outlier_ratio}, {"trial", t.trial},
                      {"seed", t.seed}, {"n", t.n}, {"planted_inliers", t.planted_inliers}};
    tj["methods"] = nlohmann::json::array();
    for (const auto& m : t.methods) {
      tj["methods"].push_back({{"method", m.method},
                               {"ok", m.ok},
                               {"status", m.status},
                               {"certified", m.certified},
                               {"inliers", m.inliers},
                               {"upper_bound", m.upper_bound},
                               {"rot_err_deg", Number(m.rot_err_deg)},
                               {"trans_err", Number(m.trans_err)},
                               {"time_s", Number(m.time_s)},
                               {"iterations", m.iterations},
                               {"iteration_cap", m.iteration_cap},
                               {"nodes", m.nodes},
                               {"outside_certified_domain", m.outside_certified_domain},
                               {"message", m.message}});
    }
    j["trials"].push_back(tj);
  }
  return j;
}

std::string InliersPlotSvg(const std::vector<MethodSummary>& rows) {
  cli::PlotSpec spec;
  spec.title = "certigeo compare: inliers found (common criterion)";
  spec.x_label = "outlier ratio";
  spec.y_label = "mean inliers";
  std::map<std::string, std::size_t> index;
  std::map<std::pair<std::string, double>, double> planted;  // (problem label, ratio) -> planted
  for (const auto& s : rows) {
    const std::string name = ShortProblem(s.problem) + ": " + s.method;
    auto it = index.find(name);
    if (it == index.end()) {
      it = index.emplace(name, spec.series.size()).first;
      spec.series.push_back({name, {}, {}});
    }
    spec.series[it->second].x.push_back(s.outlier_ratio);
    spec.series[it->second].y.push_back(s.mean_inliers);
    if (std::isfinite(s.mean_planted)) planted[{ShortProblem(s.problem), s.outlier_ratio}] = s.mean_planted;
  }
  // One "planted" series per problem whose planted counts differ from the others'.
  std::map<std::string, cli::PlotSeries> planted_series;
  for (const auto& [key, v] : planted) {
    auto& ps = planted_series[key.first];
    ps.label = key.first + ": planted";
    ps.x.push_back(key.second);
    ps.y.push_back(v);
  }
  std::vector<cli::PlotSeries> unique;
  for (auto& [p, ps] : planted_series) {
    bool same = false;
    for (auto& u : unique) same = same || (u.x == ps.x && u.y == ps.y);
    if (same) continue;
    unique.push_back(ps);
  }
  if (unique.size() == 1) unique.front().label = "planted";
  for (auto& u : unique) spec.series.push_back(u);
  return cli::RenderLinePlotSvg(spec);
}

}  // namespace certigeo::bench
