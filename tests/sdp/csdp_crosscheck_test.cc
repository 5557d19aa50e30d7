// Randomized cross-check against the `csdp` binary (Debian coinor-csdp) on generated problems
// that are strictly feasible on both sides, so the optimum is finite and attained.
// The problems go through WriteSdpa, so the writer is exercised on the way.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/certificate.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp {
namespace {

namespace fs = std::filesystem;
using certigeo::sdp::testing::TestRng;

bool HaveCsdp() { return std::system("command -v csdp > /dev/null 2>&1") == 0; }

// CSDP's two objective values (both in the SDPA convention, the same as ours).
struct CsdpResult {
  double primal = 0.0, dual = 0.0;
  bool reduced_accuracy = false;  // exit status 3
  double dimacs_max = 0.0;        // the largest of CSDP's six DIMACS error measures
};

// Runs csdp on `file`.  Accepted: exit status 0 (solved) and 3 ("partial success: SDP solved
// with reduced accuracy", which CSDP reports on some of these problems with some BLAS kernels:
// trial 0 with OpenBLAS's Zen kernels ends with a 6e-7 gap and a 7.7e-7 dual infeasibility);
// the caller then widens its tolerance by CSDP's own reported errors, which must be at most
// 1e-4.  On failure *why holds the exit status and the end of csdp's output.
bool RunCsdp(const fs::path& file, CsdpResult* result, std::string* why) {
  const fs::path log = fs::path(file).concat(".log");
  // Built with a stream: GCC 12 warns falsely (-Wrestrict) on chained std::string operator+.
  std::ostringstream cmd_stream;
  cmd_stream << "csdp " << file.string() << " " << file.string() << ".sol > " << log.string()
             << " 2>&1";
  const std::string cmd = cmd_stream.str();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::string line, tail;
  int found = 0;
  while (std::getline(in, line)) {
    tail += line + "\n";
    if (tail.size() > 600) tail.erase(0, tail.size() - 600);
    for (const auto& [key, out] : {std::pair<std::string, double*>{"Primal objective value:",
                                                                   &result->primal},
                                   std::pair<std::string, double*>{"Dual objective value:",
                                                                   &result->dual}}) {
      if (line.rfind(key, 0) == 0) {
        *out = std::strtod(line.c_str() + key.size(), nullptr);
        ++found;
      }
    }
    const std::string dimacs = "DIMACS error measures:";
    if (line.rfind(dimacs, 0) == 0) {
      std::istringstream errs(line.substr(dimacs.size()));
      double e = 0.0;
      while (errs >> e) result->dimacs_max = std::max(result->dimacs_max, std::abs(e));
    }
  }
  const int status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  result->reduced_accuracy = status == 3;
  // A "partial success" only serves as a reference while CSDP's own errors stay small: a
  // loose one would let almost any answer pass.
  const bool usable = status == 0 || (status == 3 && result->dimacs_max <= 1e-4);
  if (usable && found == 2) return true;
  const bool too_inaccurate = status == 3 && result->dimacs_max > 1e-4;
  *why = "csdp exit status " + std::to_string(status) +
         (too_inaccurate ? " with DIMACS error " + std::to_string(result->dimacs_max) + " > 1e-4"
                         : std::string()) +
         ", output ends:\n" + tail;
  return false;
}

// Random problem with blocks {PSD n1, PSD n2, LP nl} and m constraints: y0 and X0 interior.
// `density`: the share of each PSD coefficient's upper-triangle entries that are nonzero.
ConicProblem RandomFeasibleProblem(std::mt19937_64& rng, int n1, int n2, int nl, int m,
                                   double density = 0.3) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n1}, {ConeKind::PSD, n2}, {ConeKind::Nonnegative, nl}};
  p.A.resize(m);
  for (int i = 0; i < m; ++i) {
    for (int b = 0; b < 2; ++b) {
      const int n = b == 0 ? n1 : n2;
      for (int r = 0; r < n; ++r) {
        for (int c = r; c < n; ++c) {
          if (u(rng) < density) p.A[i].Add(b, r, c, g(rng));
        }
      }
    }
    for (int r = 0; r < nl; ++r) {
      if (u(rng) < 0.5) p.A[i].Add(2, r, r, g(rng));
    }
  }
  p.Normalize();
  // c = A(X0) for an interior X0; A0 = A'(y0) - Z0 for an interior Z0.
  BlockMatrix X0 = BlockMatrix::Zeros(p.cones), Z0 = BlockMatrix::Zeros(p.cones);
  for (int b = 0; b < 2; ++b) {
    const int n = p.cones[b].dim;
    Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    X0.blocks[b] = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
    B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    Z0.blocks[b] = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
  }
  for (int r = 0; r < nl; ++r) {
    X0.blocks[2](r, 0) = 0.5 + u(rng);
    Z0.blocks[2](r, 0) = 0.5 + u(rng);
  }
  p.c.resize(m);
  for (int i = 0; i < m; ++i) p.c[i] = Inner(p.cones, p.A[i], X0);
  Eigen::VectorXd y0(m);
  for (int i = 0; i < m; ++i) y0[i] = g(rng);
  BlockMatrix A0 = BlockMatrix::Zeros(p.cones);
  for (int i = 0; i < m; ++i) AddTo(p.cones, p.A[i], y0[i], &A0);
  for (int b = 0; b < 3; ++b) A0.blocks[b] -= Z0.blocks[b];
  certigeo::sdp::testing::AddDenseA0(A0, &p);
  p.Normalize();
  return p;
}

// Solves p with certigeo and with the csdp binary (through `file`): optimal, verified, and
// within 1e-6 of CSDP's objective (widened by CSDP's errors when it reports reduced accuracy).
void ExpectMatchesCsdp(const ConicProblem& p, const fs::path& file, const std::string& label) {
  std::string why;
  ASSERT_TRUE(WriteSdpa(p, file.string(), &why)) << why;
  CsdpResult csdp;
  ASSERT_TRUE(RunCsdp(file, &csdp, &why)) << label << ": csdp failed on " << file << ": " << why;
  const Settings settings;
  const Solution sol = Solve(p, settings);
  ASSERT_TRUE(IsOptimal(sol.status)) << label << ": " << sol.message;
  EXPECT_TRUE(VerifyCertificate(p, sol, settings, &why)) << label << ": " << why;
  // 1e-6 relative; when CSDP solved with reduced accuracy, plus its own gap and the largest
  // of its (relative) DIMACS errors: its objectives are then only that good.
  double tol = 1e-6 * (1.0 + std::abs(csdp.primal));
  if (csdp.reduced_accuracy) {
    tol += std::abs(csdp.primal - csdp.dual) + csdp.dimacs_max * (1.0 + std::abs(csdp.primal));
  }
  EXPECT_NEAR(sol.cert.primal_obj, csdp.primal, tol) << label;
}

fs::path ScratchDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / fs::path(name).concat(std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(CsdpCrossCheck, RandomStrictlyFeasibleProblems) {
  if (!HaveCsdp()) GTEST_SKIP() << "csdp not installed (apt-get install coinor-csdp)";
  auto rng = TestRng();
  const fs::path dir = ScratchDir("certigeo_csdp");
  for (int trial = 0; trial < 12; ++trial) {
    const int n1 = 2 + trial % 5, n2 = 1 + trial % 3, nl = 1 + trial % 4;
    const int m = 3 + (trial * 7) % 15;
    ExpectMatchesCsdp(RandomFeasibleProblem(rng, n1, n2, nl, m),
                      (dir / std::to_string(trial)).concat(".dat-s"),
                      "trial " + std::to_string(trial) + " m=" + std::to_string(m));
  }
  fs::remove_all(dir);
}

// Blocks of order 20-39 take their own step-length path (explicit L^-1 and dgemm, then
// tridiagonalization and Laguerre; docs/sdp.md): the same check on that range.
TEST(CsdpCrossCheck, RandomProblemsWithBlocksOfOrder20To39) {
  if (!HaveCsdp()) GTEST_SKIP() << "csdp not installed (apt-get install coinor-csdp)";
  auto rng = TestRng();
  const fs::path dir = ScratchDir("certigeo_csdp_mid");
  const int orders[] = {20, 23, 31, 39};
  for (int trial = 0; trial < 4; ++trial) {
    const int n1 = orders[trial], n2 = 1 + trial % 3, nl = 1 + trial % 4;
    const int m = 20 + 13 * trial;
    ExpectMatchesCsdp(RandomFeasibleProblem(rng, n1, n2, nl, m),
                      (dir / std::to_string(trial)).concat(".dat-s"),
                      "n1=" + std::to_string(n1) + " m=" + std::to_string(m));
  }
  fs::remove_all(dir);
}

// Dense coefficients on blocks of order >= 20 take the factored Schur path and the dense
// forward / adjoint maps (docs/sdp.md); order 44 also takes the LAPACK factors.
TEST(CsdpCrossCheck, RandomProblemsWithDenseCoefficients) {
  if (!HaveCsdp()) GTEST_SKIP() << "csdp not installed (apt-get install coinor-csdp)";
  auto rng = TestRng();
  const fs::path dir = ScratchDir("certigeo_csdp_dense");
  const int orders[] = {20, 26, 44};
  for (int trial = 0; trial < 3; ++trial) {
    const int n1 = orders[trial], n2 = 2 + trial, nl = 1 + trial;
    const int m = 15 + 10 * trial;
    ExpectMatchesCsdp(RandomFeasibleProblem(rng, n1, n2, nl, m, 1.0),
                      (dir / std::to_string(trial)).concat(".dat-s"),
                      "dense n1=" + std::to_string(n1) + " m=" + std::to_string(m));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace certigeo::sdp
