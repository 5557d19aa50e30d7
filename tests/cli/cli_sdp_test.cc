// `certigeo sdp` end to end: JSON contract, exit codes, errors on bad files.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sdp/blas.h"
#include "tests/cli/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using certigeo::testing::CliOut;
using certigeo::testing::RunCli;


std::string Bundled(const std::string& name) {
  return (fs::path(CERTIGEO_SOURCE_DIR) / "data" / "sdplib" / name).string();
}

TEST(CliSdp, JsonContractOnBundledTheta1) {
  const CliOut r = RunCli("sdp " + Bundled("theta1.dat-s") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"status", "primal_objective", "dual_objective", "gap_rel", "iterations",
                          "solve_time_s", "certificate_verified", "block_min_eig_X"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NEAR(j["primal_objective"].get<double>(), 23.0, 1e-6);  // SDPLIB: 2.300000e+01
  EXPECT_TRUE(j["certificate_verified"].get<bool>());
  // theta1's upper bound is proven, by the returned y or an earlier iterate.
  ASSERT_TRUE(j["safe_upper_bound"].is_number());
  const std::string witness = j["safe_upper_bound_witness"].get<std::string>();
  EXPECT_TRUE(witness == "returned_y" || witness == "earlier_iterate") << witness;
}

// The ill-posed small problems (blocks below order 20, Schur matrix below order 128) make no
// BLAS call, so their solves print the same numbers whatever kernels OpenBLAS runs (before the
// ninth session the hinf outcomes differed between machines).  Compared: the generic Prescott
// kernels, always runnable on x86-64, against each better kernel set this CPU can run.
TEST(CliSdp, SmallIllPosedSolveIsTheSameWithEveryBlasKernel) {
  const auto solve = [](const std::string& core) {
    const CliOut r =
        RunCli("sdp " + Bundled("hinf1.dat-s") + " --json", "OPENBLAS_CORETYPE=" + core);
    EXPECT_EQ(r.exit_code, 0) << core << ": " << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
    if (j.is_object()) {
      j.erase("solve_time_s");
      j.erase("setup_time_s");
    }
    return j;
  };
  const nlohmann::json reference = solve("Prescott");
  ASSERT_TRUE(reference.is_object());
  EXPECT_EQ(reference["status"], "almost_solved");
  const std::vector<std::string> cores = certigeo::sdp::RunnableOpenBlasCores();
  if (cores.empty()) GTEST_SKIP() << "this CPU runs no OpenBLAS kernels beyond Prescott's";
  for (const std::string& core : cores) EXPECT_EQ(solve(core), reference) << core;
}

// The CLI runs with the kernels the workaround of sdp/blas.h asks for: this test process loaded
// OpenBLAS without it, so it knows what the binary must report (and csdp, started from the
// binary, inherits).  CERTIGEO_BLAS_REEXEC=0 keeps the loaded kernels.
TEST(CliSdp, RunsWithTheBetterBlasKernelsWhenOpenBlasFellBack) {
  if (std::getenv("OPENBLAS_CORETYPE")) GTEST_SKIP() << "OPENBLAS_CORETYPE is set for the tests";
  const char* reexec = std::getenv("CERTIGEO_BLAS_REEXEC");
  if (reexec && std::string(reexec) == "0") GTEST_SKIP() << "CERTIGEO_BLAS_REEXEC=0 is set";
  const std::string loaded = certigeo::sdp::BlasCoreName();
  if (loaded.empty()) GTEST_SKIP() << "the BLAS is not OpenBLAS";
  const std::string better = certigeo::sdp::SuggestedOpenBlasCore();
  const std::string args = "bench sdp --problems trivial1x1 --repeat 1 --trivial-solves 10";
  const CliOut with = RunCli(args);
  ASSERT_EQ(with.exit_code, 0) << with.out;
  const std::string expected = better.empty() ? loaded : better;
  EXPECT_NE(with.out.find("BLAS: OpenBLAS, " + expected + " kernels"), std::string::npos)
      << with.out;
  const CliOut without = RunCli(args, "CERTIGEO_BLAS_REEXEC=0");
  ASSERT_EQ(without.exit_code, 0) << without.out;
  EXPECT_NE(without.out.find("BLAS: OpenBLAS, " + loaded + " kernels"), std::string::npos)
      << without.out;
}

// `bench sdp` counts a row correct against references it disproves: hinf13's verified safe
// bounds exclude the published 4.6e+01 (and CSDP's stalled 44.81, when csdp is installed).  The
// rule is checked from the row's own fields; trivial1x1, which agrees with both references,
// must not be marked so.
TEST(CliSdp, BenchCountsARowCorrectWhenItsCertificateDisprovesTheReferences) {
  const fs::path dir = fs::path(CERTIGEO_SHARED_DATA_DIR) / "sdplib";
  if (!fs::exists(dir / "hinf13.dat-s")) GTEST_SKIP() << "SDPLIB data not found at " << dir;
  const CliOut r = RunCli("bench sdp --sdplib " + dir.string() +
                          " --problems hinf13,trivial1x1 --repeat 1 --trivial-solves 10 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  ASSERT_EQ(j["rows"].size(), 2u) << r.out;
  for (const auto& row : j["rows"]) {
    const std::string name = row["problem"].get<std::string>();
    EXPECT_TRUE(row["correct"].get<bool>()) << name;
    EXPECT_TRUE(row["certificate_verified"].get<bool>()) << name;
    if (name == "trivial1x1") {
      EXPECT_FALSE(row["references_disproved"].get<bool>());
      continue;
    }
    ASSERT_EQ(name, "hinf13");
    EXPECT_TRUE(row["references_disproved"].get<bool>());
    EXPECT_EQ(row["certigeo_status"], "almost_solved");
    const double lo = row["certigeo_safe_lower_bound"].get<double>();
    const double hi = row["certigeo_safe_upper_bound"].get<double>();
    const double obj = row["certigeo_objective"].get<double>();
    EXPECT_LE(lo, obj);
    EXPECT_LE(obj, hi);
    // Disproved by more than the bench's 1e-3 agreement tolerance.
    EXPECT_GT(row["published_objective"].get<double>(), hi * (1.0 + 1e-3));
    if (row.contains("csdp_objective") && row["csdp_objective"].is_number()) {
      const double csdp = row["csdp_objective"].get<double>();
      EXPECT_TRUE(csdp > hi + 1e-3 * csdp || csdp < lo - 1e-3 * std::abs(csdp)) << csdp;
    }
  }
}

// A stalled solve claims nothing (exit 1, numerical_error) yet still proves an upper bound:
// without the extended-precision re-solve, hinf15's lowest-objective iterate, blended with 1% of
// another witness, is LMI-feasible at ~24.45, below the range [24.5, 25.5) that SDPLIB's
// 2.5e+01 allows (sdplib_test.cc re-checks it).  Which witness proves it depends on round-off;
// that one does is what is checked.
TEST(CliSdp, StalledSolveReportsItsBestProvenUpperBound) {
  const fs::path file = fs::path(CERTIGEO_SHARED_DATA_DIR) / "sdplib" / "hinf15.dat-s";
  if (!fs::exists(file)) GTEST_SKIP() << "SDPLIB data not found at " << file;
  const CliOut r = RunCli("sdp " + file.string() + " --json --no-extended-precision");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "numerical_error");
  EXPECT_FALSE(j["extended_precision"].get<bool>());
  EXPECT_FALSE(j["certificate_verified"].get<bool>());
  ASSERT_TRUE(j["safe_upper_bound"].is_number());
  EXPECT_LT(j["safe_upper_bound"].get<double>(), 24.5);
  EXPECT_LT(j["safe_upper_bound"].get<double>(), j["primal_objective"].get<double>());
  const std::string witness = j["safe_upper_bound_witness"].get<std::string>();
  EXPECT_TRUE(witness == "blended_iterate" || witness == "earlier_iterate") << witness;
}

// By default the stalled hinf15 solve is followed by the 113-bit re-solve, whose point is
// certified almost_solved (exit 0) and says where it came from.
TEST(CliSdp, ExtendedPrecisionResolveIsReported) {
  const fs::path file = fs::path(CERTIGEO_SHARED_DATA_DIR) / "sdplib" / "hinf15.dat-s";
  if (!fs::exists(file)) GTEST_SKIP() << "SDPLIB data not found at " << file;
  const CliOut r = RunCli("sdp " + file.string() + " --json");
  const auto j = nlohmann::json::parse(r.out);
  if (j["message"].get<std::string>().find("no 113-bit") != std::string::npos) {
    GTEST_SKIP() << "no 113-bit floating-point type in this build";
  }
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(j["status"], "almost_solved");
  EXPECT_TRUE(j["extended_precision"].get<bool>());
  EXPECT_TRUE(j["certificate_verified"].get<bool>());
  EXPECT_LT(j["safe_upper_bound"].get<double>(), 24.5);
  const CliOut human = RunCli("sdp " + file.string());
  EXPECT_NE(human.out.find("113-bit re-solve"), std::string::npos) << human.out;
}

TEST(CliSdp, InfeasibleProblemsAreCertifiedAnswers) {
  CliOut r = RunCli("sdp " + Bundled("infd1.dat-s") + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "dual_infeasible");
  EXPECT_TRUE(j["safe_lower_bound"].is_null()) << "(P) is unbounded below: no lower bound";
}

TEST(CliSdp, BadInputExitsTwoWithFileAndLine) {
  const fs::path bad = fs::temp_directory_path() / "certigeo_cli_bad.dat-s";
  {
    std::ofstream out(bad);
    out << "2\n1\n2\n1.0 1.0\n0 1 1 1 nan\n";
  }
  CliOut r = RunCli("sdp " + bad.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("line 5"), std::string::npos) << r.out;
  r = RunCli("sdp /nonexistent/file.dat-s");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = RunCli("sdp");  // missing argument
  EXPECT_EQ(r.exit_code, 2) << r.out;
  fs::remove(bad);
}

// --threads N reaches the solver: any count gives theta1's certified optimum (its Schur system
// is below the order that starts threads, so the answer is the same bits), and a negative count
// is a usage error.
TEST(CliSdp, ThreadsOption) {
  const std::string file = Bundled("theta1.dat-s");
  const CliOut one = RunCli("sdp " + file + " --json --threads 1");
  const CliOut two = RunCli("sdp " + file + " --json --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  ASSERT_EQ(two.exit_code, 0) << two.out;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  EXPECT_EQ(a["primal_objective"].get<double>(), b["primal_objective"].get<double>());
  EXPECT_EQ(a["iterations"], b["iterations"]);
  EXPECT_EQ(RunCli("sdp " + file + " --threads -1").exit_code, 2);
}

}  // namespace
