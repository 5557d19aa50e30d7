// `certigeo compare`: certigeo against OpenGV RANSAC and OpenCV on the same problems, scored
// with each module's InlierSet (the common criterion): synthetic sweeps over the outlier ratio
// and, with --strecha, the Strecha real data.  See docs/compare.md.
//
// Exit codes: 0 every certigeo result certified and none below a peer; 1 some certigeo result
// not certified (limits, not implemented, numerical trouble); 2 bad options or data; 3 a
// certified certigeo result has fewer inliers than a peer (a bug: listed on stderr).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bench/compare_report.h"
#include "bench/compare_strecha.h"
#include "bench/compare_thresholds.h"
#include "bench/compare_trial.h"
#include "bench/similarity_scenes.h"
#include "tools/commands.h"

namespace certigeo::cli::cmd_compare {

namespace {

constexpr int kExitCertifiedBelowPeer = 3;
/// The synthetic scenes' focal length (both pose modules' MakeSyntheticScene).
constexpr double kSyntheticFocal = 800.0;

struct CompareArgs {
  std::string problem = "all";
  int trials = 200;
  std::vector<double> outliers = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  int n = 40;
  double noise_px = 0.5;
  double epsilon_px = 2.0;
  double sim_epsilon = 0.05;
  double time_limit = 10.0;
  int threads = 1;
  std::string out_md, out_csv, plot;
  bool json = false;
  std::uint64_t seed = 1;
  std::string strecha;
  int strecha_abs_n = 50;
  int strecha_rel_n = 70;
  double strecha_outliers = 0.44;
  int strecha_cases = 0;       // per scene and problem, 0 = all
  int strecha_full = 0;        // full-size cases per scene and problem
  double strecha_full_time_limit = 60.0;
  double strecha_epsilon_px = 2.0;
};

bool Wants(const CompareArgs& a, const std::string& p) { return a.problem == "all" || a.problem == p; }

std::string CommandLine(const CompareArgs& a) {
  std::ostringstream c;
  c << "certigeo compare --problem " << a.problem << " --trials " << a.trials << " --outliers ";
  for (std::size_t k = 0; k < a.outliers.size(); ++k) c << (k ? "," : "") << a.outliers[k];
  c << " --n " << a.n << " --noise-px " << a.noise_px << " --epsilon " << a.epsilon_px
    << " --sim-epsilon " << a.sim_epsilon << " --time-limit " << a.time_limit << " --threads "
    << a.threads << " --seed " << a.seed;
  if (!a.strecha.empty()) {
    c << " --strecha " << a.strecha << " --strecha-abs-n " << a.strecha_abs_n
      << " --strecha-rel-n " << a.strecha_rel_n << " --strecha-outliers " << a.strecha_outliers
      << " --strecha-cases " << a.strecha_cases << " --strecha-full " << a.strecha_full
      << " --strecha-full-time-limit " << a.strecha_full_time_limit << " --strecha-epsilon "
      << a.strecha_epsilon_px;
  }
  return c.str();
}

bool Validate(const CompareArgs& a, std::string* why) {
  if (a.trials < 0) return *why = "--trials must be >= 0", false;
  if (a.trials == 0 && a.strecha.empty())
    return *why = "--trials 0 needs --strecha (nothing to run)", false;
  if (a.outliers.empty()) return *why = "--outliers is empty", false;
  for (double r : a.outliers)
    if (!(r >= 0.0 && r < 1.0)) return *why = "--outliers values must be in [0, 1)", false;
  if (a.n < 8) return *why = "--n must be >= 8 (the relative-pose peers need 8 matches)", false;
  if (!(a.noise_px >= 0.0) || !std::isfinite(a.noise_px)) return *why = "--noise-px must be >= 0", false;
  if (!(a.epsilon_px > 0.0) || !std::isfinite(a.epsilon_px)) return *why = "--epsilon must be > 0", false;
  if (!(a.sim_epsilon > 0.0) || !std::isfinite(a.sim_epsilon)) return *why = "--sim-epsilon must be > 0", false;
  if (!(a.time_limit > 0.0)) return *why = "--time-limit must be > 0", false;
  if (a.threads < 0) return *why = "--threads must be >= 0", false;
  if (a.strecha_abs_n < 8 || a.strecha_rel_n < 8) return *why = "--strecha-*-n must be >= 8", false;
  if (!(a.strecha_outliers >= 0.0 && a.strecha_outliers < 1.0))
    return *why = "--strecha-outliers must be in [0, 1)", false;
  if (a.strecha_cases < 0 || a.strecha_full < 0) return *why = "--strecha-cases/--strecha-full must be >= 0", false;
  if (!(a.strecha_full_time_limit > 0.0)) return *why = "--strecha-full-time-limit must be > 0", false;
  if (!(a.strecha_epsilon_px > 0.0)) return *why = "--strecha-epsilon must be > 0", false;
  return true;
}

std::uint64_t SceneSeed(std::uint64_t seed, int problem, std::size_t ratio, int trial) {
  return seed * 1000003ull + static_cast<std::uint64_t>(problem) * 100003ull +
         static_cast<std::uint64_t>(ratio) * 1009ull + static_cast<std::uint64_t>(trial);
}

bench::PeerOptions PeersFor(double inlier_ratio) {
  bench::PeerOptions p;
  p.expected_inlier_ratio = inlier_ratio;
  return p;
}

// ---- synthetic sweep ------------------------------------------------------------------------

void RunSynthetic(const CompareArgs& a, std::vector<bench::TrialOutcome>* out) {
  const int per_ratio =
      (a.trials + static_cast<int>(a.outliers.size()) - 1) / static_cast<int>(a.outliers.size());
  const char* problems[] = {"absolute_pose", "relative_pose", "similarity"};
  for (int p = 0; p < 3; ++p) {
    if (!Wants(a, problems[p])) continue;
    for (std::size_t ri = 0; ri < a.outliers.size(); ++ri) {
      const double r = a.outliers[ri];
      std::cerr << "compare " << problems[p] << " outliers " << r << ": " << std::flush;
      for (int k = 0; k < per_ratio; ++k) {
        const std::uint64_t seed = SceneSeed(a.seed, p, ri, k);
        bench::CertigeoRunOptions cg{a.time_limit, a.threads, seed};
        bench::TrialOutcome t;
        if (p == 0) {
          const auto s = absolute_pose::MakeSyntheticScene(a.n, r, a.noise_px, a.epsilon_px, seed);
          t = bench::CompareAbsolutePose(s.data, s.truth, cg, PeersFor(1.0 - r));
          t.planted_inliers = static_cast<int>(s.planted_inliers.size());
        } else if (p == 1) {
          const double eps = bench::RelativeEpsilonFromPixels(a.epsilon_px, kSyntheticFocal);
          const auto s = relative_pose::MakeSyntheticScene(a.n, r, a.noise_px, eps, seed);
          t = bench::CompareRelativePose(s.data, s.truth, cg, PeersFor(1.0 - r));
          t.planted_inliers = static_cast<int>(s.planted_inliers.size());
        } else {
          const int inl = bench::PlantedInlierCount(a.n, r);
          const auto s = bench::PlantedSimilarityScene(seed, a.n, inl, a.sim_epsilon);
          t = bench::CompareSimilarity(s.data, s.truth, cg, PeersFor(1.0 - r));
          t.planted_inliers = s.planted_inliers;
        }
        t.label = "synthetic";
        t.outlier_ratio = r;
        t.trial = k;
        t.seed = seed;
        const auto& c = t.Certigeo();
        std::cerr << (t.BestPeerInliersInDomain() > c.inliers ? (c.certified ? "!" : "x")
                                                      : (c.certified ? "." : "u"))
                  << std::flush;
        out->push_back(std::move(t));
      }
      std::cerr << "\n";
    }
  }
}

// ---- Strecha ----------------------------------------------------------------------------------

double LabelledInlierRatio(const std::vector<bool>& labels) {
  if (labels.empty()) return 0.5;
  const auto k = std::count(labels.begin(), labels.end(), true);
  return std::max(0.05, static_cast<double>(k) / static_cast<double>(labels.size()));
}

template <class Case>
int Planted(const Case& c) {
  return static_cast<int>(std::count(c.labelled_inlier.begin(), c.labelled_inlier.end(), true));
}

/// One stderr line per real-data case (they can be slow at full size).
void Progress(const bench::TrialOutcome& t) {
  std::cerr << "  " << t.label << ":";
  for (const auto& m : t.methods)
    std::cerr << " " << m.method << " " << m.inliers << (m.method == "certigeo" ? " " + m.status : "")
              << " (" << m.time_s << " s)";
  std::cerr << "\n";
}

struct StrechaOutcomes {
  std::vector<bench::TrialOutcome> sub, full;
  std::vector<std::string> notes;
};

bool RunStrecha(const CompareArgs& a, StrechaOutcomes* out, std::string* why) {
  auto scenes = bench::FindStrechaScenes(a.strecha);
  if (!scenes) return *why = scenes.error(), false;
  for (const std::string& scene : *scenes) {
    if (Wants(a, "absolute_pose")) {
      auto cases = bench::ReadStrechaAbsolute(scene, a.strecha_epsilon_px);
      if (!cases) return *why = cases.error(), false;
      int used = 0;
      for (std::size_t i = 0; i < cases->size(); ++i) {
        const auto& full = (*cases)[i];
        if (a.strecha_cases == 0 || used < a.strecha_cases) {
          const std::uint64_t seed = a.seed * 7919ull + i;
          auto sub = bench::SubsampleAbsolute(full, a.strecha_abs_n, a.strecha_outliers, seed);
          if (!sub) {
            out->notes.push_back("skipped: " + sub.error());
          } else {
            ++used;
            std::cerr << "compare strecha " << sub->label << "\n";
            auto t = bench::CompareAbsolutePose(sub->data, sub->truth,
                                                {a.time_limit, a.threads, seed},
                                                PeersFor(1.0 - a.strecha_outliers));
            t.label = sub->label + (sub->synthetic_outliers > 0
                                        ? ", " + std::to_string(sub->synthetic_outliers) + " synthetic outliers"
                                        : "");
            t.planted_inliers = Planted(*sub);
            t.outlier_ratio = 1.0 - static_cast<double>(t.planted_inliers) / t.n;
            t.seed = seed;
            Progress(t);
            out->sub.push_back(std::move(t));
          }
        }
        if (static_cast<int>(i) < a.strecha_full) {
          std::cerr << "compare strecha " << full.label << " (full, n=" << full.data.size() << ")\n";
          auto t = bench::CompareAbsolutePose(full.data, full.truth,
                                              {a.strecha_full_time_limit, a.threads, a.seed},
                                              PeersFor(LabelledInlierRatio(full.labelled_inlier)));
          t.label = full.label + " (full)";
          t.planted_inliers = Planted(full);
          t.outlier_ratio = 1.0 - static_cast<double>(t.planted_inliers) / t.n;
          t.seed = a.seed;
          Progress(t);
          out->full.push_back(std::move(t));
        }
      }
    }
    if (Wants(a, "relative_pose")) {
      auto cases = bench::ReadStrechaRelative(scene, 0.0);
      if (!cases) return *why = cases.error(), false;
      int used = 0;
      for (std::size_t i = 0; i < cases->size(); ++i) {
        auto full = (*cases)[i];
        full.data.epsilon = bench::RelativeEpsilonFromPixels(
            a.strecha_epsilon_px, 0.5 * (full.data.K1(0, 0) + full.data.K1(1, 1)));
        if (a.strecha_cases == 0 || used < a.strecha_cases) {
          const std::uint64_t seed = a.seed * 7919ull + 1000ull + i;
          auto sub = bench::SubsampleRelative(full, a.strecha_rel_n, a.strecha_outliers, seed);
          if (!sub) {
            out->notes.push_back("skipped: " + sub.error());
          } else {
            ++used;
            std::cerr << "compare strecha " << sub->label << "\n";
            auto t = bench::CompareRelativePose(sub->data, sub->truth,
                                                {a.time_limit, a.threads, seed},
                                                PeersFor(1.0 - a.strecha_outliers));
            t.label = sub->label + (sub->synthetic_outliers > 0
                                        ? ", " + std::to_string(sub->synthetic_outliers) + " synthetic outliers"
                                        : "");
            t.planted_inliers = Planted(*sub);
            t.outlier_ratio = 1.0 - static_cast<double>(t.planted_inliers) / t.n;
            t.seed = seed;
            Progress(t);
            out->sub.push_back(std::move(t));
          }
        }
        if (static_cast<int>(i) < a.strecha_full) {
          std::cerr << "compare strecha " << full.label << " (full, n=" << full.data.size() << ")\n";
          auto t = bench::CompareRelativePose(full.data, full.truth,
                                              {a.strecha_full_time_limit, a.threads, a.seed},
                                              PeersFor(LabelledInlierRatio(full.labelled_inlier)));
          t.label = full.label + " (full)";
          t.planted_inliers = Planted(full);
          t.outlier_ratio = 1.0 - static_cast<double>(t.planted_inliers) / t.n;
          t.seed = a.seed;
          Progress(t);
          out->full.push_back(std::move(t));
        }
      }
    }
  }
  return true;
}

// ---- report ------------------------------------------------------------------------------------

int Totals(const std::vector<bench::TrialOutcome>& ts, int* certified) {
  *certified = 0;
  for (const auto& t : ts) *certified += t.Certigeo().certified ? 1 : 0;
  return static_cast<int>(ts.size());
}

std::string Markdown(const CompareArgs& a, const std::vector<bench::TrialOutcome>& synth,
                     const StrechaOutcomes& real) {
  std::ostringstream md;
  md << "## certigeo compare\n\n`" << CommandLine(a) << "`\n\n";
  if (!synth.empty()) {
    const int per_ratio =
        (a.trials + static_cast<int>(a.outliers.size()) - 1) / static_cast<int>(a.outliers.size());
    md << "### Synthetic sweep\n\n" << per_ratio << " trials per outlier ratio and problem (fixed "
       << "seeds), n = " << a.n << ", noise " << a.noise_px << " px; tolerance " << a.epsilon_px
       << " px (absolute pose: reprojection error; relative pose: |f2'Ef1| <= "
       << bench::RelativeEpsilonFromPixels(a.epsilon_px, kSyntheticFocal)
       << "), similarity epsilon " << a.sim_epsilon << "; certigeo time limit " << a.time_limit
       << " s per solve, " << (a.threads == 0 ? std::string("all") : std::to_string(a.threads))
       << " thread(s). Every model is scored with the module's InlierSet.\n\n";
    md << bench::SummaryMarkdown(bench::Summarize(synth));
  }
  auto real_section = [&](const char* title, const std::vector<bench::TrialOutcome>& ts) {
    if (ts.empty()) return;
    md << "### " << title << "\n\n";
    for (const std::string problem : {"absolute_pose", "relative_pose"}) {
      std::vector<bench::TrialOutcome> sel;
      for (const auto& t : ts)
        if (t.problem == problem) sel.push_back(t);
      if (sel.empty()) continue;
      int cert = 0;
      const int total = Totals(sel, &cert);
      md << "#### " << problem << " (certified " << cert << "/" << total << "; rot err deg / "
         << bench::TranslationErrorName(problem) << ")\n\n" << bench::InstanceMarkdown(sel);
    }
  };
  real_section("Strecha, subsampled", real.sub);
  real_section("Strecha, full size", real.full);
  for (const auto& n : real.notes) md << "- " << n << "\n";
  if (!real.notes.empty()) md << "\n";
  return md.str();
}

bool WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return static_cast<bool>(f);
}

int Run(const CompareArgs& a) {
  std::string why;
  if (!Validate(a, &why)) {
    std::cerr << "certigeo compare: " << why << "\n";
    return kExitBadInput;
  }
  cv::setNumThreads(1);  // one thread for every method unless --threads says otherwise for certigeo
  std::vector<bench::TrialOutcome> synth;
  StrechaOutcomes real;
  if (!a.strecha.empty() && !RunStrecha(a, &real, &why)) {
    std::cerr << "certigeo compare: " << why << "\n";
    return kExitBadInput;
  }
  if (a.trials > 0) RunSynthetic(a, &synth);

  std::vector<bench::TrialOutcome> all = synth;
  all.insert(all.end(), real.sub.begin(), real.sub.end());
  all.insert(all.end(), real.full.begin(), real.full.end());
  const std::string md = Markdown(a, synth, real);
  if (a.json) {
    nlohmann::json j = bench::TrialsJson(all, bench::Summarize(all));
    j["command"] = CommandLine(a);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << md;
  }
  if (!a.out_md.empty() && !WriteFile(a.out_md, md)) {
    std::cerr << "certigeo compare: cannot write " << a.out_md << "\n";
    return kExitBadInput;
  }
  if (!a.out_csv.empty() && !WriteFile(a.out_csv, bench::TrialsCsv(all))) {
    std::cerr << "certigeo compare: cannot write " << a.out_csv << "\n";
    return kExitBadInput;
  }
  if (!a.plot.empty()) {
    if (synth.empty()) {
      std::cerr << "certigeo compare: --plot needs the synthetic sweep (--trials > 0); not written\n";
    } else if (!WriteFile(a.plot, bench::InliersPlotSvg(bench::Summarize(synth)))) {
      std::cerr << "certigeo compare: cannot write " << a.plot << "\n";
      return kExitBadInput;
    }
  }
  const auto bad = bench::CertifiedBelowPeer(all);
  for (const auto* t : bad) {
    std::cerr << "certigeo compare: BUG: certified certigeo result below a peer: " << t->problem
              << " " << t->label << " outliers " << t->outlier_ratio << " seed " << t->seed
              << ": certigeo " << t->Certigeo().inliers << " (bound " << t->Certigeo().upper_bound
              << "), best peer " << t->BestPeerInliersInDomain() << "\n";
  }
  if (!bad.empty()) return kExitCertifiedBelowPeer;
  int cert = 0;
  const int total = Totals(all, &cert);
  return cert == total ? kExitCertified : kExitUncertified;
}

void RegisterCompareCommand(CLI::App* app, int* exit_code) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app->add_subcommand(
      "compare",
      "certigeo vs OpenGV RANSAC vs OpenCV on synthetic sweeps and Strecha data (exit 0 all "
      "certified, 1 some not certified, 2 bad input, 3 a certified result below a peer)");
  cmd->add_option("--problem", a->problem, "absolute_pose, relative_pose, similarity or all")
      ->check(CLI::IsMember({"absolute_pose", "relative_pose", "similarity", "all"}))
      ->capture_default_str();
  cmd->add_option("--trials", a->trials,
                  "synthetic trials per problem, split evenly over the outlier ratios (0 = none)")
      ->capture_default_str();
  cmd->add_option("--outliers", a->outliers, "outlier ratios of the sweep, comma separated")
      ->delimiter(',');
  cmd->add_option("--n", a->n, "matches per synthetic problem")->capture_default_str();
  cmd->add_option("--noise-px", a->noise_px, "pixel noise of the synthetic pose scenes")
      ->capture_default_str();
  cmd->add_option("--epsilon", a->epsilon_px,
                  "tolerance in pixels (absolute pose: reprojection; relative pose: converted to "
                  "|f2'Ef1| <= sqrt(2) eps / f)")
      ->capture_default_str();
  cmd->add_option("--sim-epsilon", a->sim_epsilon, "similarity inlier distance")->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit, "seconds per certigeo solve")->capture_default_str();
  cmd->add_option("--threads", a->threads, "certigeo worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--out-md", a->out_md, "write the Markdown report");
  cmd->add_option("--out-csv", a->out_csv, "write one CSV row per trial and method");
  cmd->add_option("--plot", a->plot, "write an SVG plot of inliers vs outlier ratio");
  cmd->add_flag("--json", a->json, "print JSON (summary and per-trial data) instead of Markdown");
  cmd->add_option("--seed", a->seed, "base seed of the scenes")->capture_default_str();
  cmd->add_option("--strecha", a->strecha,
                  "Strecha data: a scene folder or a folder holding strecha_* scenes");
  cmd->add_option("--strecha-abs-n", a->strecha_abs_n, "subsample size, absolute pose")
      ->capture_default_str();
  cmd->add_option("--strecha-rel-n", a->strecha_rel_n, "subsample size, relative pose")
      ->capture_default_str();
  cmd->add_option("--strecha-outliers", a->strecha_outliers,
                  "outlier ratio of the subsamples (synthetic outliers when the data has too few)")
      ->capture_default_str();
  cmd->add_option("--strecha-cases", a->strecha_cases,
                  "subsampled cases per scene and problem (0 = all)")
      ->capture_default_str();
  cmd->add_option("--strecha-full", a->strecha_full, "full-size cases per scene and problem")
      ->capture_default_str();
  cmd->add_option("--strecha-full-time-limit", a->strecha_full_time_limit,
                  "seconds per certigeo solve at full size")
      ->capture_default_str();
  cmd->add_option("--strecha-epsilon", a->strecha_epsilon_px,
                  "tolerance in pixels on the Strecha data")
      ->capture_default_str();
  cmd->callback([a, exit_code]() { *exit_code = Run(*a); });
}

const bool kRegisteredCompare = RegisterTopCommand("compare", &RegisterCompareCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_compare
