// "No heap allocation inside the iteration loop" (issue 2): every workspace is sized in Setup().
// This binary counts malloc calls (Eigen, std containers and operator new all end there) while
// Solve() runs with an iteration limit of k and of k + 2: setup-free, both runs pay the same
// for the result and its certificate (whose candidate list is full after 6 iterations; the
// lowest-objective candidate is passed only after a stall, not at an iteration limit), so any
// difference is an allocation made by an iteration.
#include <atomic>
#include <cstdlib>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/solver.h"
#include "tests/sdp/test_util.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CERTIGEO_COUNT_MALLOC 0  // the sanitizer owns malloc
#else
#define CERTIGEO_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace

#if CERTIGEO_COUNT_MALLOC
// glibc's own entry point: memory from it is released by the ordinary free().
extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace certigeo::sdp {
namespace {

using certigeo::sdp::testing::TestRng;

// Strictly feasible on both sides: c = A(X0), A0 = A'(y0) - Z0 with X0, Z0 interior.  Blocks:
// PSD n (coefficients of the given density), 4x4 PSD, LP 3, SOC 4.
ConicProblem FeasibleProblem(std::mt19937_64& rng, int n, int m, double density) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n}, {ConeKind::PSD, 4}, {ConeKind::Nonnegative, 3},
             {ConeKind::SecondOrder, 4}};
  p.A.resize(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    auto& a = p.A[static_cast<size_t>(i)];
    a.Add(0, i % n, i % n, 1.0);
    for (int r = 0; r < n; ++r) {
      for (int c = r; c < n; ++c) {
        if (u(rng) < density) a.Add(0, r, c, g(rng));
      }
    }
    a.Add(1, i % 4, (i + 1) % 4, g(rng));
    a.Add(2, i % 3, i % 3, g(rng));  // vector cones: entry (r, r) is element r
    a.Add(3, i % 4, i % 4, g(rng));
  }
  p.Normalize();
  BlockMatrix X0 = BlockMatrix::Zeros(p.cones), Z0 = BlockMatrix::Zeros(p.cones);
  for (int b = 0; b < 2; ++b) {
    X0.blocks[b].setIdentity();
    Z0.blocks[b].setIdentity();
  }
  X0.blocks[2].setOnes();
  Z0.blocks[2].setOnes();
  X0.blocks[3](0, 0) = Z0.blocks[3](0, 0) = 1.0;  // the SOC's axis
  p.c.resize(m);
  for (int i = 0; i < m; ++i) p.c[i] = Inner(p.cones, p.A[static_cast<size_t>(i)], X0);
  BlockMatrix A0 = BlockMatrix::Zeros(p.cones);
  for (int i = 0; i < m; ++i) AddTo(p.cones, p.A[static_cast<size_t>(i)], 0.1 * g(rng), &A0);
  for (int b = 0; b < 4; ++b) A0.blocks[b] -= Z0.blocks[b];
  certigeo::sdp::testing::AddDenseA0(A0, &p);
  p.Normalize();
  return p;
}

// malloc calls during one Solve() of an already set-up Solver, and the iterations it ran.
long MallocsInSolve(const ConicProblem& p, int max_iter, int* iterations) {
  Settings settings;
  settings.max_iter = max_iter;
  settings.threads = 2;  // m >= 1000 below: the thread team's Run must not allocate either
  // Both runs end at the limit with the same status: a run that met the reduced tier would
  // end as almost_solved, with another message to allocate (seen with n = 104..120).
  settings.tol_gap_rel = settings.tol_feas = 1e-200;
  settings.reduced_tol_gap_rel = settings.reduced_tol_feas = 1e-200;
  Solver solver;
  std::string why;
  EXPECT_TRUE(solver.Setup(p, settings, &why)) << why;
  g_mallocs = 0;
  g_counting = true;
  const Solution sol = solver.Solve();
  g_counting = false;
  *iterations = sol.iterations;
  return g_mallocs.load();
}

TEST(Allocation, NoneInsideTheIterationLoop) {
  if (!CERTIGEO_COUNT_MALLOC) GTEST_SKIP() << "malloc is the sanitizer's in this build";
  auto rng = TestRng();
  // Sparse and dense coefficients (the per-entry and the factored Schur paths), block orders
  // on both sides of 20, 40 and 100 (Eigen, BLAS and LAPACK kernels, Lanczos step lengths),
  // a large block whose coefficients touch few entries (products formed on that pattern), and a
  // Schur system of order >= 1000 (factored and assembled by the thread team).
  const struct {
    int n, m;
    double density;
  } cases[] = {{12, 30, 0.1}, {22, 43, 0.02}, {22, 43, 1.0}, {44, 40, 0.05}, {120, 40, 0.02},
               {120, 12, 0.001}, {50, 1050, 0.004}};
  for (const auto& c : cases) {
    const ConicProblem p = FeasibleProblem(rng, c.n, c.m, c.density);
    int it_short = 0, it_long = 0;
    const long short_run = MallocsInSolve(p, 7, &it_short);
    const long long_run = MallocsInSolve(p, 9, &it_long);
    const std::string label = "n = " + std::to_string(c.n) + ", density " + std::to_string(c.density);
    // The loop really ran 7 and 9 times (the solve did not converge first) ...
    ASSERT_EQ(it_short, 7) << label;
    ASSERT_EQ(it_long, 9) << label;
    // ... and the counter sees the result's own allocations, so it is live.
    EXPECT_GT(short_run, 0) << label;
    EXPECT_EQ(long_run, short_run) << label << ": " << (long_run - short_run)
                                   << " allocations in two more iterations";
  }
}

}  // namespace
}  // namespace certigeo::sdp
