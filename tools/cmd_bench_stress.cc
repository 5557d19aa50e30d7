// `certigeo bench stress`: many random problems per module, each claim checked by means that
// share no code path with the solver that made it.  A "contradiction" is a certified claim
// that an independent check refutes: an SDP status its re-derived certificate does not support
// (sdp::VerifyCertificate recomputes everything from the data); a consensus "optimal" that a
// model found by exhaustive or random minimal samples (+ local optimization) beats; a reported
// inlier set its own model does not have.  The figure to keep at zero is `contradictions`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bench/csdp_runner.h"
#include "bench/sdp_generators.h"
#include "problems/similarity/incumbent_search.h"
#include "problems/similarity/solve_similarity.h"
#include "sdp/certificate.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"
#include "tools/commands.h"
#include "tools/stress_tally.h"

namespace certigeo::cli::cmd_bench_stress {

namespace {

struct StressArgs {
  int count = 1000;                 ///< problems per module
  std::string modules = "all";
  std::uint64_t seed = 1;
  bool json = false;
  int csdp_every = 50;              ///< cross-check every k-th SDP against csdp (0 = never)
};

// ---- sdp -------------------------------------------------------------------------------

StressTally StressSdp(const StressArgs& args) {
  StressTally t("sdp");
  std::mt19937_64 rng(args.seed);
  const std::string csdp = bench::FindCsdp();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("certigeo_stress_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (int k = 0; k < args.count; ++k) {
    const int n = std::uniform_int_distribution<int>(1, 14)(rng);
    const int m = std::uniform_int_distribution<int>(1, std::max(1, n * (n + 1) / 2))(rng);
    const int nnz = std::uniform_int_distribution<int>(1, 4)(rng);
    const sdp::ConicProblem p = bench::MakeRandomStandardSdp(n, m, nnz, rng());
    const sdp::Settings settings;
    const sdp::Solution sol = sdp::Solve(p, settings);
    const bool claims = sdp::IsOptimal(sol.status) || sol.status == sdp::Status::PrimalInfeasible ||
                        sol.status == sdp::Status::DualInfeasible;
    t.Count(claims);
    std::string why;
    if (claims && !sdp::VerifyCertificate(p, sol, settings, &why)) {
      t.Contradiction("n=" + std::to_string(n) + " m=" + std::to_string(m) + ": " + why);
      continue;
    }
    // Both sides strictly feasible by construction: an infeasibility claim is wrong.
    if (sol.status == sdp::Status::PrimalInfeasible || sol.status == sdp::Status::DualInfeasible) {
      t.Contradiction("infeasibility claimed on a strictly feasible problem, n=" +
                      std::to_string(n));
      continue;
    }
    if (!csdp.empty() && args.csdp_every > 0 && k % args.csdp_every == 0 &&
        sdp::IsOptimal(sol.status)) {
      const std::string file = (dir / ("p" + std::to_string(k) + ".dat-s")).string();
      if (!sdp::WriteSdpa(p, file, &why)) continue;
      const bench::CsdpResult c = bench::RunCsdp(csdp, file, dir.string());
      if (c.ran && c.exit_code == 0 && c.has_objective) {
        t.CrossChecked();
        const double ref = c.dual_obj;  // CSDP's dual = SDPA's primal c'x
        const double err = std::abs(sol.cert.primal_obj - ref) / std::max(1.0, std::abs(ref));
        if (err > 1e-5) {
          t.Contradiction("csdp disagrees on n=" + std::to_string(n) + ": " +
                          std::to_string(sol.cert.primal_obj) + " vs " + std::to_string(ref));
        }
      }
    }
  }
  std::filesystem::remove_all(dir);
  return t;
}

// ---- similarity ------------------------------------------------------------------------

// Adversarial scenes: noise up to the threshold, nearly flat or nearly collinear clouds,
// structured decoys, up to 90% outliers.
similarity::SimilarityData RandomSimilarityScene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  const int n = std::uniform_int_distribution<int>(4, 30)(rng);
  const double outlier_ratio = 0.9 * unit(rng);
  const double eps = 0.05;
  const double noise = eps * (unit(rng) < 0.5 ? 0.3 : 1.0);
  // Anisotropy: a flat (z ~ 0) or thin (y, z ~ 0) cloud in a third of the scenes each.
  const double sy = unit(rng) < 0.33 ? 0.02 : 1.0, sz = unit(rng) < 0.5 ? 0.02 : 1.0;
  Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                          .toRotationMatrix();
  const double s = std::exp(std::log(0.2) + unit(rng) * (std::log(5.0) - std::log(0.2)));
  const Eigen::Vector3d t(10 * u(rng), 10 * u(rng), 10 * u(rng));
  Eigen::Matrix3d R2 = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                           .toRotationMatrix();
  similarity::SimilarityData d;
  d.epsilon = eps;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(u(rng), sy * u(rng), sz * u(rng));
    Eigen::Vector3d q;
    const double kind = unit(rng);
    if (kind >= outlier_ratio) {
      q = s * R * p + t + noise * unit(rng) * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    } else if (kind < 0.3 * outlier_ratio) {
      q = s * R2 * p + t;  // a decoy consensus
    } else {
      q = t + 3.0 * s * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    d.source.push_back(p);
    d.target.push_back(q);
  }
  return d;
}

// The largest consensus an independent search finds: every triple (small N) or random triples,
// each fitted in closed form and grown by local optimization.
int IndependentConsensus(const similarity::SimilarityData& d, std::mt19937_64& rng) {
  const int n = d.size();
  int best = 0;
  auto try_triple = [&](int a, int b, int c) {
    similarity::Candidate cand;
    if (!similarity::FitSimilarity(d, {a, b, c}, &cand.model)) return;
    cand.inliers = similarity::InlierSet(d, cand.model);
    similarity::LocalOptimize(d, &cand);
    best = std::max(best, static_cast<int>(similarity::InlierSet(d, cand.model).size()));
  };
  if (n <= 16) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        for (int c = b + 1; c < n; ++c) try_triple(a, b, c);
  } else {
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int k = 0; k < 2000; ++k) {
      const int a = pick(rng), b = pick(rng), c = pick(rng);
      if (a != b && b != c && a != c) try_triple(a, b, c);
    }
  }
  return best;
}

StressTally StressSimilarity(const StressArgs& args) {
  StressTally t("similarity");
  std::mt19937_64 rng(args.seed + 101);
  for (int k = 0; k < args.count; ++k) {
    const similarity::SimilarityData d = RandomSimilarityScene(rng);
    similarity::SolveOptions o;
    o.num_threads = 1;
    o.seed = rng();
    o.time_limit_s = 10;  // adversarial thin clouds can search long; uncertified = no claim
    const similarity::SolveResult r = similarity::SolveSimilarity(d, o);
    if (r.status == "invalid_input") {
      t.Rejected();
      continue;
    }
    const bool claims = r.status == "optimal";
    t.Count(claims);
    if (r.inliers != similarity::InlierSet(d, r.model) || r.num_inliers > r.upper_bound) {
      t.Contradiction("scene " + std::to_string(k) + ": reported inliers inconsistent");
      continue;
    }
    if (!claims) continue;
    const int other = IndependentConsensus(d, rng);
    t.CrossChecked();
    if (other > r.num_inliers) {
      t.Contradiction("scene " + std::to_string(k) + " (n=" + std::to_string(d.size()) +
                      "): optimal " + std::to_string(r.num_inliers) + " but a sample finds " +
                      std::to_string(other));
    }
  }
  return t;
}

// ---- driver ----------------------------------------------------------------------------

int Run(const StressArgs& args) {
  if (args.count <= 0) {
    std::cerr << "certigeo bench stress: --count must be positive\n";
    return kExitBadInput;
  }
  std::vector<StressTally> tallies;
  const auto want = [&](const std::string& m) {
    return args.modules == "all" || ("," + args.modules + ",").find("," + m + ",") != std::string::npos;
  };
  const auto start = std::chrono::steady_clock::now();
  if (want("sdp")) tallies.push_back(StressSdp(args));
  if (want("similarity")) tallies.push_back(StressSimilarity(args));
  for (const StressModule& m : ExtraStressModules()) {
    if (want(m.name)) tallies.push_back(m.run(args.count, args.seed));
  }
  if (tallies.empty()) {
    std::cerr << "certigeo bench stress: no module matches --modules " << args.modules << "\n";
    return kExitBadInput;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return PrintStressReport(tallies, wall, args.json);
}

void RegisterBenchStressCommand(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<StressArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "stress", "Random problems per module; every certified claim checked independently");
  cmd->add_option("--count", args->count, "problems per module")->capture_default_str();
  cmd->add_option("--modules", args->modules, "comma-separated modules, or all")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->add_option("--csdp-every", args->csdp_every,
                  "cross-check every k-th SDP against the csdp binary (0 = never)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchStress = RegisterBenchCommand("stress", &RegisterBenchStressCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_stress
