// `certigeo bench triangulation`: reproduces Härenstam-Nielsen et al. (CVPR 2023), Sec. 6, on the
// simulation of Sec. 6.1 (MakeSyntheticTrack):
//   - Fig. 3: % tight (certified) for RT and RTF, n = 3, 5, 7, over sigma and 0..n-2 outliers;
//   - Fig. 4: % tight for RT at n = 25, 30 with 0, 10, 20, 25 outliers;
//   - Table 2: the relaxation against exhaustive MLESAC (who finds the lower TLS cost);
//   - timing: median time per solve, certigeo against CSDP on the same relaxation written as SDPA
//     (BuildRelaxationSdp + WriteSdpa), for RT n=7, RT n=30, RTF n=7, RTF n=25.
// Prints Markdown (or JSON), optionally writes it (--out) and an SVG plot of Fig. 3 (--plot).
// --sweep runs only the tightness-vs-noise part, over chosen sigmas, view counts, outlier counts
// and relaxations (T, TF, RT, RTF), and plots the fraction tight per relaxation (docs/plots.md).
// See docs/benchmarks_triangulation.md for measured results.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/csdp_runner.h"
#include "problems/triangulation/triangulation.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"
#include "tools/bench_report.h"
#include "tools/commands.h"
#include "tools/json_util.h"
#include "tools/svg_plot.h"

namespace certigeo::cli::cmd_bench_triangulation {

namespace {

namespace fs = std::filesystem;
namespace tri = certigeo::triangulation;
using Clock = std::chrono::steady_clock;

struct Args {
  int trials = 20;  ///< RT trials per Fig. 3 cell; RTF and n >= 25 use fewer (see Plan)
  std::string out, plot;
  bool json = false, quick = false, skip_rtf25 = false, timing_only = false;
  int threads = 1;
  // --sweep: tightness vs noise only; every relaxation solves the same `trials` problems per
  // (views, outliers, sigma) cell.
  bool sweep = false;
  std::vector<double> sweep_sigmas = {1, 10, 20, 40, 60, 80, 100};
  std::vector<int> sweep_views = {3, 5, 7};
  std::vector<int> sweep_outliers;  ///< empty: 0..n-2 for each n
  std::vector<std::string> sweep_relaxations = {"rt", "rtf"};
  /// --sweep --no-cheirality: the paper's TLS (no depth test, RTF without the cheirality rows),
  /// so the tightness rate compares like for like with the paper's figures.
  bool no_cheirality = false;
  /// --sweep: trial indices start here (seeds depend on the index), so a later run extends an
  /// earlier one's sample with new problems instead of repeating them.
  int first_trial = 0;
};

/// Trials per cell for each part, from --trials (the paper's ratios: 750 RT vs 120 RTF per
/// sigma in Fig. 3, 45 per cell in Fig. 4).
struct Plan {
  std::vector<double> sigmas, big_sigmas;
  int rt_trials = 0, rtf_trials = 0, big_trials = 0, timing_trials = 0;
};

Plan MakePlan(const Args& a) {
  Plan p;
  p.sigmas = a.quick ? std::vector<double>{10, 40, 80} : std::vector<double>{1, 10, 20, 40, 60, 80, 100};
  p.big_sigmas = a.quick ? std::vector<double>{20} : std::vector<double>{10, 40, 80};
  p.rt_trials = std::max(1, a.trials);
  p.rtf_trials = std::max(1, a.trials / 5);
  p.big_trials = std::max(1, a.trials / 4);
  p.timing_trials = a.quick ? 3 : 10;
  return p;
}

std::uint64_t Seed(int n, int k, int sigma_index, int trial) {
  return 1000003ull * static_cast<std::uint64_t>(n) + 10007ull * static_cast<std::uint64_t>(k) +
         101ull * static_cast<std::uint64_t>(sigma_index) + 7919ull * 1000ull * static_cast<std::uint64_t>(trial);
}

// ---- One trial ------------------------------------------------------------------------------

/// Relaxation against MLESAC on one problem (Table 2 categories).
enum class Versus { RelaxationBetter, Same, RansacBetter };

struct Trial {
  bool rt_run = false, rt_tight = false, rtf_run = false, rtf_tight = false, mlesac_run = false;
  double rt_err = NAN, rtf_err = NAN, rt_time = NAN, rtf_time = NAN;
  double rt_cost = NAN, rt_bound = NAN, mlesac_cost = NAN;
  Versus versus = Versus::Same;
  bool both_planted = false;     ///< relaxation and MLESAC both return the planted inlier set
  bool bound_violated = false;   ///< a tight bound above MLESAC's cost (would be a bug)
};

/// Same cost up to round-off of two refinements of the same inlier set.
Versus Compare(double relaxation_cost, double ransac_cost) {
  const double tol = 1e-6 * std::max(1.0, std::min(relaxation_cost, ransac_cost));
  if (relaxation_cost < ransac_cost - tol) return Versus::RelaxationBetter;
  if (ransac_cost < relaxation_cost - tol) return Versus::RansacBetter;
  return Versus::Same;
}

Trial RunTrial(int n, int k, double sigma, std::uint64_t seed, bool rt, bool rtf, bool mlesac) {
  Trial t;
  tri::SyntheticTrack s = tri::MakeSyntheticTrack(n, k, sigma, seed);
  tri::SolveOptions options;
  options.one_view_fallback = false;  // "tight" counts the relaxation's certificates only
  options.sdp_threads = 1;            // trials run in parallel (RunParallel)
  if (rt) {
    s.problem.relaxation = tri::Relaxation::RT;
    const tri::TriangulationResult r = tri::Triangulate(s.problem, options);
    t.rt_run = true;
    t.rt_tight = r.certified;
    t.rt_err = (r.point - s.truth).norm();
    t.rt_time = r.time_s;
    t.rt_cost = r.cost;
    t.rt_bound = r.lower_bound;
    if (mlesac) {
      const tri::TriangulationResult m = tri::TriangulateMlesac(s.problem, options);
      t.mlesac_run = true;
      t.mlesac_cost = m.cost;
      t.versus = Compare(r.cost, m.cost);
      t.both_planted = r.inliers == s.planted_inliers && m.inliers == s.planted_inliers;
      t.bound_violated = r.certified && m.cost < r.lower_bound - 1e-6 * std::max(1.0, m.cost);
    }
  }
  if (rtf) {
    s.problem.relaxation = tri::Relaxation::RTF;
    const tri::TriangulationResult r = tri::Triangulate(s.problem, options);
    t.rtf_run = true;
    t.rtf_tight = r.certified;
    t.rtf_err = (r.point - s.truth).norm();
    t.rtf_time = r.time_s;
  }
  return t;
}

/// Runs `count` independent trials on `threads` threads; results in trial order.
template <class F>
auto RunParallel(int count, int threads, F make) -> std::vector<decltype(make(0))> {
  std::vector<decltype(make(0))> out(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i; (i = next.fetch_add(1)) < count;) out[i] = make(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  return out;
}

// ---- Cells ----------------------------------------------------------------------------------

struct Cell {
  int n = 0, k = 0;
  double sigma = 0;
  std::vector<Trial> trials;
  int Count(bool Trial::*run, bool Trial::*flag) const {
    int c = 0;
    for (const Trial& t : trials) c += (t.*run && t.*flag) ? 1 : 0;
    return c;
  }
  int Runs(bool Trial::*run) const { return Count(run, run); }
  double Pct(bool Trial::*run, bool Trial::*flag) const {
    const int r = Runs(run);
    return r ? 100.0 * Count(run, flag) / r : NAN;
  }
  double MedianOf(bool Trial::*run, double Trial::*v) const {
    std::vector<double> xs;
    for (const Trial& t : trials)
      if (t.*run) xs.push_back(t.*v);
    return Median(xs);
  }
};

Cell RunCell(int n, int k, double sigma, int sigma_index, int rt_trials, int rtf_trials,
             bool mlesac, int threads) {
  Cell c;
  c.n = n;
  c.k = k;
  c.sigma = sigma;
  const int count = std::max(rt_trials, rtf_trials);
  c.trials = RunParallel(count, threads, [&](int i) {
    return RunTrial(n, k, sigma, Seed(n, k, sigma_index, i), i < rt_trials, i < rtf_trials, mlesac);
  });
  return c;
}

// ---- Timing against CSDP ----------------------------------------------------------------------

struct TimingRow {
  std::string label;
  tri::Relaxation relaxation = tri::Relaxation::RT;
  int n = 0, k = 0;
  double sigma = 20;
  double target_s = 0;
  /// Also time the full SDP (Triangulate without the fast path, sdp::Solve, csdp).  Off for RTF
  /// n = 25: ~32000 constraints, a dense Schur complement of ~8 GB per iteration.
  bool full_solves = true;
  int runs = 0, certified = 0, dual = 0, m = 0, csdp_ok = 0;
  double triangulate = NAN, full_sdp = NAN, solver = NAN, csdp = NAN, max_obj_diff = NAN;
  std::string note;
};

TimingRow MakeTimingRow(const std::string& label, tri::Relaxation r, int n, int k, double target_s) {
  TimingRow row;
  row.label = label;
  row.relaxation = r;
  row.n = n;
  row.k = k;
  row.target_s = target_s;
  return row;
}

/// CSDP forms a dense m x m Schur complement; beyond this many constraints it is skipped.
constexpr int kCsdpMaxConstraints = 12000;
/// After one run longer than this, a configuration is not repeated.
constexpr double kSlowSeconds = 60.0;

double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

void RunTiming(TimingRow* row, int trials, const std::string& csdp, const fs::path& tmp) {
  std::vector<double> tt, tf, ts, tc;
  double max_diff = 0.0;
  bool any_diff = false;
  for (int i = 0; i < trials; ++i) {
    tri::SyntheticTrack s = tri::MakeSyntheticTrack(row->n, row->k, row->sigma, 777000 + i);
    s.problem.relaxation = row->relaxation;
    tri::SolveOptions options;
    const tri::TriangulationResult fast = tri::Triangulate(s.problem, options);
    tt.push_back(fast.time_s);
    row->certified += fast.certified ? 1 : 0;
    row->dual += fast.dual_certificate ? 1 : 0;
    ++row->runs;
    if (!row->full_solves) continue;
    options.dual_certificate_first = false;  // always the full SDP solve
    tf.push_back(tri::Triangulate(s.problem, options).time_s);

    double scale = 1.0;
    const sdp::ConicProblem sdp_problem = tri::BuildRelaxationSdp(s.problem, row->relaxation, &scale);
    row->m = sdp_problem.num_vars();
    const auto t0 = Clock::now();
    const sdp::Solution sol = sdp::Solve(sdp_problem);
    ts.push_back(Seconds(t0));
    if (!csdp.empty() && row->m <= kCsdpMaxConstraints) {
      const std::string file = (tmp / ("tri_" + std::to_string(i) + ".dat-s")).string();
      std::string why;
      if (sdp::WriteSdpa(sdp_problem, file, &why)) {
        const bench::CsdpResult cr = bench::RunCsdp(csdp, file, tmp.string());
        if (cr.ran && cr.has_objective && cr.exit_code == 0) {
          ++row->csdp_ok;
          tc.push_back(cr.wall_s);
          if (sdp::IsOptimal(sol.status)) {
            const double d = std::abs(sol.cert.primal_obj - cr.dual_obj) /
                             std::max(1.0, std::abs(cr.dual_obj));
            max_diff = std::max(max_diff, d);
            any_diff = true;
          }
        }
        fs::remove(file);
      }
    }
    if (std::max({tt.back(), tf.back(), ts.back(), tc.empty() ? 0.0 : tc.back()}) > kSlowSeconds) break;
  }
  if (!row->full_solves) row->note = "full SDP not run (m ~ 51 n^2)";
  else if (csdp.empty()) row->note = "csdp not found";
  else if (row->m > kCsdpMaxConstraints) row->note = "csdp skipped (m = " + std::to_string(row->m) + ")";
  row->triangulate = Median(tt);
  row->full_sdp = Median(tf);
  row->solver = Median(ts);
  row->csdp = Median(tc);
  row->max_obj_diff = any_diff ? max_diff : NAN;
}

// ---- Report ---------------------------------------------------------------------------------

std::string Fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string FmtTime(double s) {
  if (!std::isfinite(s)) return "-";
  if (s < 1.0) return Fmt("%.2f ms", s * 1e3);
  return Fmt("%.2f s", s);
}

struct Table2Row {
  int n = 0;
  bool tight = false;
  int better = 0, same = 0, ransac = 0, both_planted = 0, violated = 0;
};

std::vector<Table2Row> Table2(const std::vector<Cell>& cells, int n) {
  Table2Row rows[2];
  rows[0].n = rows[1].n = n;
  rows[0].tight = true;
  for (const Cell& c : cells) {
    if (c.n != n) continue;
    for (const Trial& t : c.trials) {
      if (!t.mlesac_run) continue;
      Table2Row& r = rows[t.rt_tight ? 0 : 1];
      r.better += t.versus == Versus::RelaxationBetter;
      r.same += t.versus == Versus::Same;
      r.ransac += t.versus == Versus::RansacBetter;
      r.both_planted += t.both_planted;
      r.violated += t.bound_violated;
    }
  }
  return {rows[0], rows[1]};
}

void TightnessTable(std::ostringstream& md, const std::vector<Cell>& cells, bool Trial::*run,
                    bool Trial::*flag, const std::vector<double>& sigmas, const std::vector<int>& ns) {
  md << "| n | outliers |";
  for (double s : sigmas) md << " σ=" << Fmt("%g", s) << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < sigmas.size(); ++i) md << "---|";
  md << "\n";
  for (int n : ns) {
    for (int k = 0; k <= n; ++k) {
      bool any = false;
      std::ostringstream line;
      line << "| " << n << " | " << k << " |";
      for (double s : sigmas) {
        const Cell* found = nullptr;
        for (const Cell& c : cells)
          if (c.n == n && c.k == k && c.sigma == s) found = &c;
        if (found && found->Runs(run) > 0) {
          any = true;
          line << " " << Fmt("%.0f%%", found->Pct(run, flag)) << " (" << found->Runs(run) << ") |";
        } else {
          line << " - |";
        }
      }
      if (any) md << line.str() << "\n";
    }
  }
}

double OverallPct(const std::vector<Cell>& cells, bool Trial::*run, bool Trial::*flag, int* runs) {
  int r = 0, f = 0;
  for (const Cell& c : cells) {
    r += c.Runs(run);
    f += c.Count(run, flag);
  }
  *runs = r;
  return r ? 100.0 * f / r : NAN;
}

// ---- Tightness plot (Fig. 3 style) ------------------------------------------------------------

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// Tight / run counts of one relaxation at one (n, sigma), summed over the outlier counts.
struct TightCount {
  std::string relaxation;  ///< "t", "tf", "rt", "rtf"
  int n = 0;
  double sigma = 0;
  int runs = 0, tight = 0;
};

/// Fraction tight vs sigma: one line per (relaxation, n), colour by relaxation, marker by n;
/// the label drops "n=" when only one view count was run.
PlotSpec TightnessPlot(const std::vector<TightCount>& counts, const std::vector<std::string>& relaxations,
                       const std::vector<int>& ns, const std::string& outliers_note) {
  PlotSpec spec;
  spec.title = "Tight (certified) relaxations vs noise, Sec. 6.1 simulation, " + outliers_note;
  spec.x_label = "noise sigma (px)";
  spec.y_label = "fraction tight (certified)";
  spec.y_min = 0.0;
  spec.y_max = 1.0;
  const auto colour = [](const std::string& r) {
    return r == "t" ? "#1f77b4" : r == "tf" ? "#ff7f0e" : r == "rt" ? "#d62728" : "#2ca02c";
  };
  const Marker markers[] = {Marker::Circle, Marker::Square, Marker::Triangle, Marker::Diamond};
  for (const std::string& r : relaxations) {
    for (std::size_t ni = 0; ni < ns.size(); ++ni) {
      PlotSeries series;
      series.label = Upper(r);
      if (ns.size() > 1) {
        series.label += " n=";
        series.label += std::to_string(ns[ni]);
      }
      series.colour = colour(r);
      series.marker = markers[ni % 4];
      series.dashed = ni % 2 == 1;
      for (const TightCount& c : counts) {
        if (c.relaxation != r || c.n != ns[ni]) continue;
        series.x.push_back(c.sigma);
        series.y.push_back(c.runs ? static_cast<double>(c.tight) / c.runs : NAN);
      }
      if (!series.x.empty()) spec.series.push_back(series);
    }
  }
  SortPointsByX(&spec);
  return spec;
}

PlotSpec Fig3Plot(const std::vector<Cell>& cells, const std::vector<double>& sigmas) {
  std::vector<TightCount> counts;
  for (int which = 0; which < 2; ++which) {
    bool Trial::*run = which ? &Trial::rtf_run : &Trial::rt_run;
    bool Trial::*flag = which ? &Trial::rtf_tight : &Trial::rt_tight;
    for (int n : {3, 5, 7}) {
      for (double s : sigmas) {
        TightCount tc{which ? "rtf" : "rt", n, s, 0, 0};
        for (const Cell& c : cells)
          if (c.n == n && c.sigma == s) {
            tc.runs += c.Runs(run);
            tc.tight += c.Count(run, flag);
          }
        counts.push_back(tc);
      }
    }
  }
  return TightnessPlot(counts, {"rt", "rtf"}, {3, 5, 7}, "0..n-2 outliers");
}

nlohmann::json CellJson(const Cell& c) {
  return {{"n", c.n}, {"outliers", c.k}, {"sigma", c.sigma},
          {"rt_runs", c.Runs(&Trial::rt_run)}, {"rt_tight_pct", Number(c.Pct(&Trial::rt_run, &Trial::rt_tight))},
          {"rtf_runs", c.Runs(&Trial::rtf_run)}, {"rtf_tight_pct", Number(c.Pct(&Trial::rtf_run, &Trial::rtf_tight))},
          {"rt_median_error", Number(c.MedianOf(&Trial::rt_run, &Trial::rt_err))},
          {"rtf_median_error", Number(c.MedianOf(&Trial::rtf_run, &Trial::rtf_err))},
          {"rt_median_time_s", Number(c.MedianOf(&Trial::rt_run, &Trial::rt_time))},
          {"rtf_median_time_s", Number(c.MedianOf(&Trial::rtf_run, &Trial::rtf_time))}};
}

// ---- --sweep: tightness vs noise only ---------------------------------------------------------

/// One (relaxation, n, outliers, sigma) cell of the sweep.
struct SweepCell {
  std::string relaxation;
  int n = 0, k = 0;
  double sigma = 0;
  int runs = 0, tight = 0;
  double median_error = NAN, median_time = NAN;
};

struct SweepSolve {
  bool tight = false;
  double error = NAN, time = NAN;
};

std::uint64_t SweepSeed(int n, int k, double sigma, int trial) {
  return 0x7157ull + 1000003ull * static_cast<std::uint64_t>(n) +
         10007ull * static_cast<std::uint64_t>(k) +
         101ull * static_cast<std::uint64_t>(std::llround(sigma * 1000.0)) +
         7919ull * 1000ull * static_cast<std::uint64_t>(trial);
}

int RunSweep(const Args& args) {
  const char* cmd = "certigeo bench triangulation --sweep";
  std::vector<tri::Relaxation> relaxations;
  for (const std::string& name : args.sweep_relaxations) {
    tri::Relaxation r = tri::Relaxation::RT;
    if (!tri::ParseRelaxation(name, &r) || r == tri::Relaxation::Auto) {
      std::cerr << cmd << ": unknown relaxation \"" << name << "\" (t, tf, rt, rtf)\n";
      return kExitBadInput;
    }
    relaxations.push_back(r);
  }
  if (relaxations.empty() || args.sweep_sigmas.empty() || args.sweep_views.empty()) {
    std::cerr << cmd << ": --relaxations, --sigmas and --views must not be empty\n";
    return kExitBadInput;
  }
  for (double s : args.sweep_sigmas)
    if (!(s >= 0.0) || !std::isfinite(s)) {
      std::cerr << cmd << ": --sigmas must be finite and >= 0\n";
      return kExitBadInput;
    }
  for (int n : args.sweep_views)
    if (n < 2 || n > 40) {
      std::cerr << cmd << ": --views must be in 2..40\n";
      return kExitBadInput;
    }
  for (int k : args.sweep_outliers)
    if (k < 0) {
      std::cerr << cmd << ": --outliers must be >= 0\n";
      return kExitBadInput;
    }
  const auto start = Clock::now();
  std::vector<SweepCell> cells;
  for (int n : args.sweep_views) {
    std::vector<int> ks;
    if (args.sweep_outliers.empty()) {
      for (int k = 0; k <= n - 2; ++k) ks.push_back(k);
    } else {
      for (int k : args.sweep_outliers)
        if (k <= n - 2) ks.push_back(k);  // at least two inliers
    }
    for (int k : ks) {
      for (double sigma : args.sweep_sigmas) {
        // Every relaxation solves the same problems (same seeds).
        const auto solves = RunParallel(args.trials, args.threads, [&](int i) {
          tri::SyntheticTrack s =
              tri::MakeSyntheticTrack(n, k, sigma, SweepSeed(n, k, sigma, args.first_trial + i));
          s.problem.cheirality = !args.no_cheirality;
          std::vector<SweepSolve> out;
          for (tri::Relaxation r : relaxations) {
            s.problem.relaxation = r;
            tri::SolveOptions options;
            options.one_view_fallback = false;  // count the relaxation's certificates only
            options.sdp_threads = 1;            // trials run in parallel (RunParallel)
            const tri::TriangulationResult res = tri::Triangulate(s.problem, options);
            out.push_back({res.certified, (res.point - s.truth).norm(), res.time_s});
          }
          return out;
        });
        for (std::size_t ri = 0; ri < relaxations.size(); ++ri) {
          SweepCell c;
          c.relaxation = tri::RelaxationName(relaxations[ri]);
          c.n = n;
          c.k = k;
          c.sigma = sigma;
          std::vector<double> errors, times;
          for (const auto& trial : solves) {
            ++c.runs;
            c.tight += trial[ri].tight ? 1 : 0;
            errors.push_back(trial[ri].error);
            times.push_back(trial[ri].time);
          }
          c.median_error = Median(errors);
          c.median_time = Median(times);
          cells.push_back(c);
        }
      }
    }
    std::cerr << "bench triangulation --sweep: n = " << n << " done (" << Fmt("%.1f", Seconds(start))
              << " s)\n";
  }

  // Sums over the outlier counts per (relaxation, n, sigma), in sweep order.
  std::vector<TightCount> counts;
  for (const std::string& name : args.sweep_relaxations)
    for (int n : args.sweep_views)
      for (double sigma : args.sweep_sigmas) {
        TightCount tc{name, n, sigma, 0, 0};
        for (const SweepCell& c : cells)
          if (c.relaxation == name && c.n == n && c.sigma == sigma) {
            tc.runs += c.runs;
            tc.tight += c.tight;
          }
        if (tc.runs > 0) counts.push_back(tc);
      }
  std::string outliers_note = "0..n-2 outliers";
  if (!args.sweep_outliers.empty()) {
    outliers_note = "outliers";
    for (std::size_t i = 0; i < args.sweep_outliers.size(); ++i) {
      outliers_note += i ? "," : " ";
      outliers_note += std::to_string(args.sweep_outliers[i]);
    }
  }

  std::ostringstream md;
  md << "# certigeo bench triangulation --sweep\n\n"
     << "Tightness vs noise on the Sec. 6.1 simulation of Härenstam-Nielsen et al. (CVPR 2023), "
     << outliers_note << "; " << args.trials << " problems per (views, outliers, σ), the same "
        "problems for every relaxation. Tight = `certified`. Cells: % tight (runs), summed over "
        "the outlier counts. T and TF are the non-robust relaxations (every view an inlier). "
     << (args.no_cheirality
             ? "TLS without the depth test (--no-cheirality: the paper's cost; a view behind its "
               "camera is scored by its projection).\n\n"
             : "TLS with the depth test (a view behind its camera is an outlier; RTF with the "
               "cheirality rows).\n\n")
     << "| relaxation | n |";
  for (double s : args.sweep_sigmas) md << " σ=" << Fmt("%g", s) << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < args.sweep_sigmas.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& name : args.sweep_relaxations)
    for (int n : args.sweep_views) {
      bool any = false;
      std::ostringstream line;
      line << "| " << Upper(name) << " | " << n << " |";
      for (double sigma : args.sweep_sigmas) {
        const TightCount* found = nullptr;
        for (const TightCount& tc : counts)
          if (tc.relaxation == name && tc.n == n && tc.sigma == sigma) found = &tc;
        if (found) {
          any = true;
          line << " " << Fmt("%.0f%%", 100.0 * found->tight / found->runs) << " (" << found->runs
               << ") |";
        } else {
          line << " - |";
        }
      }
      if (any) md << line.str() << "\n";
    }
  md << "\nTotal " << Fmt("%.1f", Seconds(start)) << " s on " << args.threads << " thread(s).\n";

  nlohmann::json json = {{"sweep", true}, {"trials", args.trials},
                         {"first_trial", args.first_trial}, {"threads", args.threads},
                         {"sigmas", args.sweep_sigmas}, {"views", args.sweep_views},
                         {"relaxations", args.sweep_relaxations},
                         {"cheirality", !args.no_cheirality}};
  json["cells"] = nlohmann::json::array();
  for (const SweepCell& c : cells)
    json["cells"].push_back({{"relaxation", c.relaxation}, {"n", c.n}, {"outliers", c.k},
                             {"sigma", c.sigma}, {"runs", c.runs}, {"tight", c.tight},
                             {"median_error", Number(c.median_error)},
                             {"median_time_s", Number(c.median_time)}});
  if (!args.plot.empty()) {
    std::string why;
    if (!WriteLinePlotSvg(TightnessPlot(counts, args.sweep_relaxations, args.sweep_views, outliers_note),
                          args.plot, &why)) {
      std::cerr << cmd << ": " << why << "\n";
      return kExitBadInput;
    }
    std::cerr << cmd << ": wrote " << args.plot << "\n";
  }
  return EmitBenchReport(md.str(), json, args.json, args.out, cmd, kExitCertified);
}

int Run(const Args& args) {
  if (args.trials < 1 || args.threads < 1 || args.first_trial < 0) {
    std::cerr << "certigeo bench triangulation: --trials and --threads must be >= 1, "
                 "--first-trial >= 0\n";
    return kExitBadInput;
  }
  if (args.sweep) return RunSweep(args);
  const Plan plan = MakePlan(args);
  const auto start = Clock::now();
  std::vector<Cell> small, big;
  if (!args.timing_only) {
  for (int n : {3, 5, 7})
    for (int k = 0; k <= n - 2; ++k)
      for (std::size_t si = 0; si < plan.sigmas.size(); ++si)
        small.push_back(RunCell(n, k, plan.sigmas[si], static_cast<int>(si), plan.rt_trials,
                                plan.rtf_trials, true, args.threads));
  for (int n : {25, 30})
    for (int k : {0, 10, 20, 25})
      for (std::size_t si = 0; si < plan.big_sigmas.size(); ++si)
        big.push_back(RunCell(n, k, plan.big_sigmas[si], 50 + static_cast<int>(si),
                              plan.big_trials, 0, true, args.threads));
  }
  const double grid_s = Seconds(start);

  std::vector<TimingRow> timing = {
      MakeTimingRow("RT n=7", tri::Relaxation::RT, 7, 2, 2e-3),
      MakeTimingRow("RT n=30", tri::Relaxation::RT, 30, 10, 50e-3),
      MakeTimingRow("RTF n=7", tri::Relaxation::RTF, 7, 2, 100e-3),
      MakeTimingRow("RTF n=25", tri::Relaxation::RTF, 25, 8, 60.0),
  };
  timing.back().full_solves = false;
  const std::string csdp = bench::FindCsdp();
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path() / ("certigeo_bench_tri_" + std::to_string(::getpid()));
  fs::create_directories(tmp, ec);
  for (TimingRow& row : timing) {
    if (row.relaxation == tri::Relaxation::RTF && row.n > 7 && args.skip_rtf25) {
      row.note = "skipped (--skip-rtf25)";
      continue;
    }
    RunTiming(&row, plan.timing_trials, csdp, tmp);
  }
  fs::remove_all(tmp, ec);

  // ---- Markdown.
  std::ostringstream md;
  md << "# certigeo bench triangulation" << (args.quick ? " (--quick)" : "") << "\n\n"
     << "Simulation of Härenstam-Nielsen et al. (CVPR 2023) Sec. 6.1: cameras on a sphere of radius 2, "
        "point in the unit cube, Reichstag intrinsics, threshold 200 px. Tight = `certified` (rank one "
        "AND refined cost equal to the bound). Cells show % tight (trials).\n\n";
  int rt_runs = 0, rtf_runs = 0, big_runs = 0;
  const double rt_all = OverallPct(small, &Trial::rt_run, &Trial::rt_tight, &rt_runs);
  const double rtf_all = OverallPct(small, &Trial::rtf_run, &Trial::rtf_tight, &rtf_runs);
  const double big_all = OverallPct(big, &Trial::rt_run, &Trial::rt_tight, &big_runs);
  nlohmann::json table2 = nlohmann::json::array();
  if (!args.timing_only) {
  md << "## Headline\n\n| measure | certigeo | paper |\n|---|---|---|\n"
     << "| RTF tight, all n = 3, 5, 7 runs | " << Fmt("%.2f%%", rtf_all) << " of " << rtf_runs
     << " | 99.92% |\n";
  for (const Cell& c : small)
    if (c.n == 7 && c.k == 3 && c.sigma <= 40)
      md << "| RT tight, n = 7, 3 outliers, σ = " << Fmt("%g", c.sigma) << " | "
         << Fmt("%.0f%%", c.Pct(&Trial::rt_run, &Trial::rt_tight)) << " of " << c.Runs(&Trial::rt_run)
         << " | > 90% (σ ≤ 40) |\n";
  md << "| RT tight, all n = 3, 5, 7 runs | " << Fmt("%.2f%%", rt_all) << " of " << rt_runs << " | - |\n"
     << "| RT tight, all n = 25, 30 runs | " << Fmt("%.2f%%", big_all) << " of " << big_runs << " | Fig. 4 |\n\n";

  md << "## Fig. 3: RT, % tight\n\n";
  TightnessTable(md, small, &Trial::rt_run, &Trial::rt_tight, plan.sigmas, {3, 5, 7});
  md << "\n## Fig. 3: RTF, % tight\n\n";
  TightnessTable(md, small, &Trial::rtf_run, &Trial::rtf_tight, plan.sigmas, {3, 5, 7});
  md << "\n## Fig. 4: RT at n = 25, 30, % tight\n\n";
  TightnessTable(md, big, &Trial::rt_run, &Trial::rt_tight, plan.big_sigmas, {25, 30});

  md << "\n## Table 2: RT vs exhaustive MLESAC (every RT trial above)\n\n"
     << "| views | tight | relaxation better | same solution | MLESAC better | both = planted inliers | "
        "MLESAC below a tight bound |\n|---|---|---|---|---|---|---|\n";
  for (int n : {3, 5, 7, 25, 30}) {
    for (const Table2Row& r : Table2(n >= 25 ? big : small, n)) {
      md << "| " << n << " | " << (r.tight ? "yes" : "no") << " | " << r.better << " | " << r.same
         << " | " << r.ransac << " | " << r.both_planted << " | " << r.violated << " |\n";
      table2.push_back({{"n", n}, {"tight", r.tight}, {"relaxation_better", r.better},
                        {"same", r.same}, {"mlesac_better", r.ransac},
                        {"both_planted", r.both_planted}, {"bound_violations", r.violated}});
    }
  }
  md << "\n(Paper, Table 2, RT rows for n = 3/5/7: tight 69/257/446 relaxation better, "
        "2331/4542/6744 same, 0 MLESAC better; the paper's n = 25/30 rows use RTF, these use RT.)\n";

  }
  md << "\n## Timing: median per solve (σ = 20 px)\n\n"
     << "`Triangulate` = the full method (dual-certificate fast path first); `full SDP` = Triangulate "
        "with `dual_certificate_first = false`; `sdp::Solve` = certigeo's solver alone on "
        "`BuildRelaxationSdp`; `csdp` = the CSDP binary on the same SDP as SDPA (wall clock, process "
        "included). Ratio = sdp::Solve / csdp. Certified (k): k of them by the dual certificate "
        "alone, without an SDP solve.\n\n"
     << "| case | outliers | runs | certified | m | Triangulate | full SDP | sdp::Solve | csdp | ratio | "
        "max rel. obj. diff | target | met |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json timing_json = nlohmann::json::array();
  for (const TimingRow& r : timing) {
    const bool met = std::isfinite(r.triangulate) && r.triangulate < r.target_s;
    md << "| " << r.label << " | " << r.k << " | " << r.runs << " | " << r.certified << " ("
       << r.dual << ") | " << (r.m > 0 ? std::to_string(r.m) : std::string("-"))
       << " | " << FmtTime(r.triangulate) << " | " << FmtTime(r.full_sdp) << " | " << FmtTime(r.solver)
       << " | " << (r.note.empty() ? FmtTime(r.csdp) : r.note) << " | " << Fmt("%.2f", r.solver / r.csdp)
       << " | " << Fmt("%.1e", r.max_obj_diff) << " | < " << FmtTime(r.target_s) << " | "
       << (r.runs == 0 ? "not run" : met ? "yes" : "**no**") << " |\n";
    timing_json.push_back({{"case", r.label}, {"outliers", r.k}, {"sigma", r.sigma}, {"runs", r.runs},
                           {"certified", r.certified}, {"dual_certificate", r.dual}, {"m", r.m},
                           {"triangulate_s", Number(r.triangulate)}, {"full_sdp_s", Number(r.full_sdp)},
                           {"sdp_solve_s", Number(r.solver)}, {"csdp_s", Number(r.csdp)},
                           {"csdp_ok", r.csdp_ok}, {"max_rel_obj_diff", Number(r.max_obj_diff)},
                           {"target_s", r.target_s}, {"met", met}, {"note", r.note}});
  }
  md << "\nGrid time " << Fmt("%.1f", grid_s) << " s on " << args.threads << " thread(s); total "
     << Fmt("%.1f", Seconds(start)) << " s.\n";

  nlohmann::json json = {{"quick", args.quick}, {"trials", args.trials}, {"threads", args.threads},
                         {"rtf_tight_pct", Number(rtf_all)}, {"rt_tight_pct", Number(rt_all)},
                         {"rt_big_tight_pct", Number(big_all)}, {"table2", table2}, {"timing", timing_json}};
  json["fig3"] = nlohmann::json::array();
  for (const Cell& c : small) json["fig3"].push_back(CellJson(c));
  json["fig4"] = nlohmann::json::array();
  for (const Cell& c : big) json["fig4"].push_back(CellJson(c));

  if (!args.plot.empty()) {
    std::string why;
    if (!WriteLinePlotSvg(Fig3Plot(small, plan.sigmas), args.plot, &why)) {
      std::cerr << "certigeo bench triangulation: " << why << "\n";
      return kExitBadInput;
    }
  }
  return EmitBenchReport(md.str(), json, args.json, args.out, "certigeo bench triangulation",
                         kExitCertified);
}

void RegisterBenchTriangulationCommand(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = bench->add_subcommand(
      "triangulation", "robust triangulation: the paper's Fig. 3, Fig. 4, Table 2 and timings vs CSDP");
  cmd->add_option("--trials", args->trials,
                  "RT trials per Fig. 3 cell (RTF: trials/5, n >= 25: trials/4)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "also write the Markdown report to this file");
  cmd->add_option("--plot", args->plot,
                  "write the Fig. 3 tightness plot (SVG): fraction tight vs sigma per relaxation");
  cmd->add_flag("--json", args->json, "print JSON instead of Markdown");
  cmd->add_flag("--quick", args->quick, "three noise levels, fewer timing runs");
  cmd->add_flag("--skip-rtf25", args->skip_rtf25, "leave out the RTF n=25 timing row");
  cmd->add_flag("--timing-only", args->timing_only,
                "only the timing table (no Fig. 3, Fig. 4, Table 2 grid)");
  cmd->add_option("--threads", args->threads, "threads for the grid trials (timings run serially)")
      ->capture_default_str();
  cmd->add_flag("--sweep", args->sweep,
                "tightness vs noise only (no MLESAC, Fig. 4 or timings): --sigmas x --views x "
                "--outliers, --trials problems per cell, each solved by every --relaxations");
  cmd->add_option("--sigmas", args->sweep_sigmas, "--sweep: noise levels (px), comma separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--views", args->sweep_views, "--sweep: view counts n, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--outliers", args->sweep_outliers,
                  "--sweep: outlier counts (those <= n-2 are run; default 0..n-2)")
      ->delimiter(',');
  cmd->add_option("--relaxations", args->sweep_relaxations, "--sweep: any of t, tf, rt, rtf")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--first-trial", args->first_trial,
                  "--sweep: index of the first trial (problems first..first+trials-1 per cell)")
      ->capture_default_str();
  cmd->add_flag("--no-cheirality", args->no_cheirality,
                "--sweep: the paper's TLS, without the depth test (a view behind its camera is "
                "scored by its projection; RTF without the cheirality rows)");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchTriangulation =
    RegisterBenchCommand("triangulation", &RegisterBenchTriangulationCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_triangulation
