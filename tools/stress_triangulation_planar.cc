// `certigeo bench stress --modules triangulation-planar`: street-level rigs, the tracks on
// which RT is often not tight and auto's inlier-set route carries the certificate.  Camera
// centres lie in one horizontal plane (a vehicle or a walking operator), the point a few metres
// off it.  Each track is solved twice, with the route (default) and without it (RT, then RTF);
// both bounds are valid, so neither may exceed the other answer's cost, and two certified
// answers must have the same cost.  The planted point and jittered copies of the answer must
// not cost less than a certified bound either.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "problems/triangulation/triangulation.h"
#include "tools/stress_tally.h"

namespace certigeo::cli::stress_triangulation_planar {

namespace {

namespace tri = triangulation;

tri::Camera LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target) {
  tri::Camera cam;
  cam.K << 1000.0, 0, 960, 0, 1000.0, 540, 0, 0, 1;
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = z.cross(x).transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * centre;
  return cam;
}

StressTally StressPlanarTriangulation(int count, std::uint64_t seed) {
  StressTally t("triangulation-planar");
  std::mt19937_64 rng(seed + 909);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    const int n = std::uniform_int_distribution<int>(3, 5)(rng);  // the RTF reference is slow past 5
    const int outliers = unit(rng) < 0.3 ? 1 : 0;
    const double sigma = 3.0 * unit(rng);
    // Point 8-20 m ahead, up to 1.5 m above or below the cameras' plane z = 0.
    const Eigen::Vector3d point(4.0 * (unit(rng) - 0.5), 8.0 + 12.0 * unit(rng),
                                1.5 * (2.0 * unit(rng) - 1.0));
    tri::TriangulationProblem p;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d centre(6.0 * (unit(rng) - 0.5), 3.0 * unit(rng), 0.0);
      const Eigen::Vector3d aim = point + Eigen::Vector3d(gauss(rng), gauss(rng), 0.3 * gauss(rng));
      const tri::Camera cam = LookAt(centre, aim);
      const Eigen::Vector3d u = cam.K * (cam.R * point + cam.t);
      Eigen::Vector2d obs = u.head<2>() / u.z() + sigma * Eigen::Vector2d(gauss(rng), gauss(rng));
      if (i < outliers) obs = Eigen::Vector2d(1920.0 * unit(rng), 1080.0 * unit(rng));
      p.cameras.push_back(cam);
      p.observations.push_back(obs);
      p.threshold_px.push_back(10.0);
    }
    tri::SolveOptions with_route;
    tri::SolveOptions without_route;
    without_route.max_inlier_sets = 0;
    const tri::TriangulationResult a = tri::Triangulate(p, with_route);
    if (a.status == "invalid_input") {
      t.Rejected();
      continue;
    }
    t.Count(a.certified);
    const tri::TriangulationResult b = tri::Triangulate(p, without_route);
    const double tol_a = 1e-5 * std::max(1.0, a.cost), tol_b = 1e-5 * std::max(1.0, b.cost);
    const std::string id = "track " + std::to_string(k) + " (n " + std::to_string(n) + ", " +
                           std::to_string(outliers) + " outlier): ";
    if (std::abs(tri::TlsCost(p, a.point) - a.cost) > 1e-6 * std::max(1.0, a.cost)) {
      t.Contradiction(id + "reported cost is not the point's TLS cost");
      continue;
    }
    if (a.lower_bound > b.cost + tol_b || b.lower_bound > a.cost + tol_a) {
      t.Contradiction(id + "bound " + std::to_string(a.lower_bound) + " / " +
                      std::to_string(b.lower_bound) + " above the other cost " +
                      std::to_string(b.cost) + " / " + std::to_string(a.cost));
      continue;
    }
    if (a.certified && b.certified && std::abs(a.cost - b.cost) > tol_a + tol_b) {
      t.Contradiction(id + "two certified costs differ: " + std::to_string(a.cost) + " vs " +
                      std::to_string(b.cost));
      continue;
    }
    if (!a.certified) continue;
    t.CrossChecked();
    double best_other = tri::TlsCost(p, point);
    for (int s = 0; s < 50; ++s) {
      const Eigen::Vector3d X = a.point + 0.01 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      best_other = std::min(best_other, tri::TlsCost(p, X));
    }
    if (best_other < a.lower_bound - 1e-4 * std::max(1.0, a.lower_bound)) {
      t.Contradiction(id + "certified bound " + std::to_string(a.lower_bound) +
                      " but a point has TLS cost " + std::to_string(best_other));
    }
  }
  return t;
}

const bool kRegisteredStressTriangulationPlanar =
    RegisterStressModule({"triangulation-planar", &StressPlanarTriangulation});

}  // namespace

}  // namespace certigeo::cli::stress_triangulation_planar
