// `certigeo bench stress` run of the triangulation module.  A certified point claims its TLS
// cost is the global minimum (= the relaxation's bound).  Independent checks: the cost is
// recomputed from the point; no other point — the planted truth, every two-view DLT point
// refined by nothing, random points near the truth — has a lower TLS cost than the bound.
// A quarter of the tracks use the paper's TLS without the depth test (cheirality = false).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "problems/triangulation/triangulation.h"
#include "tools/stress_tally.h"

namespace certigeo::cli::stress_triangulation {

namespace {

StressTally StressTriangulation(int count, std::uint64_t seed) {
  StressTally t("triangulation");
  std::mt19937_64 rng(seed + 404);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    const int n = std::uniform_int_distribution<int>(3, 6)(rng);  // RTF fallbacks past 6 take seconds
    const int outliers = std::uniform_int_distribution<int>(0, n - 2)(rng);
    const double sigma = 40.0 * unit(rng);
    triangulation::SyntheticTrack track =
        triangulation::MakeSyntheticTrack(n, outliers, sigma, rng());
    // Every fourth track under the paper's TLS (no depth test); TlsCost follows the flag, so
    // the checks below hold the claim to the criterion it was made under.
    track.problem.cheirality = k % 4 != 3;
    const triangulation::TriangulationResult r =
        triangulation::Triangulate(track.problem, triangulation::SolveOptions());
    if (r.status == "invalid_input") {
      t.Rejected();
      continue;
    }
    t.Count(r.certified);
    const double cost = triangulation::TlsCost(track.problem, r.point);
    if (std::abs(cost - r.cost) > 1e-6 * std::max(1.0, cost) || r.lower_bound > r.cost * (1 + 1e-6) + 1e-6) {
      t.Contradiction("track " + std::to_string(k) + ": reported cost/bound inconsistent");
      continue;
    }
    if (!r.certified) continue;
    t.CrossChecked();
    // Tolerance: the certificate's own relative tolerance on the cost.
    const double floor = r.lower_bound - 1e-4 * std::max(1.0, r.lower_bound);
    double best_other = triangulation::TlsCost(track.problem, track.truth);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        Eigen::Vector3d X;
        if (triangulation::TriangulateDlt(track.problem, {a, b}, &X)) {
          best_other = std::min(best_other, triangulation::TlsCost(track.problem, X));
        }
      }
    }
    for (int s = 0; s < 50; ++s) {
      const Eigen::Vector3d X = r.point + 0.01 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      best_other = std::min(best_other, triangulation::TlsCost(track.problem, X));
    }
    if (best_other < floor) {
      t.Contradiction("track " + std::to_string(k) + ": certified bound " +
                      std::to_string(r.lower_bound) + " but a point has TLS cost " +
                      std::to_string(best_other));
    }
  }
  return t;
}

const bool kRegisteredStressTriangulation =
    RegisterStressModule({"triangulation", &StressTriangulation});

}  // namespace

}  // namespace certigeo::cli::stress_triangulation
