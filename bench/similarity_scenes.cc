#include "bench/similarity_scenes.h"

#include <cmath>

#include <Eigen/Geometry>

namespace certigeo::bench {

namespace {

using similarity::SimilarityModel;

/// A target for `p` under `m`, displaced by at most 0.3 epsilon in a random direction.
Eigen::Vector3d NoisyImage(std::mt19937_64& rng, const SimilarityModel& m,
                           const Eigen::Vector3d& p, double epsilon) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d dir(u(rng), u(rng), u(rng));
  if (dir.norm() < 1e-12) dir = Eigen::Vector3d::UnitX();
  return m.Apply(p) + dir.normalized() * (0.3 * epsilon * std::abs(u(rng)));
}

/// Far outlier: uniform in a box 20x the transformed cube, centred on the true translation.
Eigen::Vector3d FarOutlier(std::mt19937_64& rng, const SimilarityModel& m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return m.t + 20.0 * m.scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
}

}  // namespace

int PlantedInlierCount(int n, double outlier_ratio) {
  return static_cast<int>(std::lround(static_cast<double>(n) * (1.0 - outlier_ratio)));
}

similarity::SimilarityModel RandomSimilarityModel(std::mt19937_64& rng, double smin,
                                                  double smax) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> ls(std::log(smin), std::log(smax));
  SimilarityModel m;
  Eigen::Vector4d q(u(rng), u(rng), u(rng), u(rng));
  if (q.norm() < 1e-12) q = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  m.R = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  m.scale = std::exp(ls(rng));
  m.t = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0;
  return m;
}

SimilarityScene PlantedSimilarityScene(std::uint64_t seed, int n, int n_inliers, double epsilon) {
  return StructuredSimilarityScene(seed, n, n_inliers, 0, epsilon);
}

SimilarityScene StructuredSimilarityScene(std::uint64_t seed, int n, int n_true, int n_decoy,
                                          double epsilon) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimilarityScene s;
  s.truth = RandomSimilarityModel(rng, s.data.scale_min, s.data.scale_max);
  const SimilarityModel decoy = n_decoy > 0 ? RandomSimilarityModel(rng, s.data.scale_min,
                                                                    s.data.scale_max)
                                            : SimilarityModel{};
  s.data.epsilon = epsilon;
  s.planted_inliers = n_true;
  s.decoy_inliers = n_decoy;
  s.data.source.reserve(static_cast<std::size_t>(n));
  s.data.target.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d q;
    if (i < n_true) {
      q = NoisyImage(rng, s.truth, p, epsilon);
    } else if (i < n_true + n_decoy) {
      q = NoisyImage(rng, decoy, p, epsilon);
    } else {
      q = FarOutlier(rng, s.truth);
    }
    s.data.source.push_back(p);
    s.data.target.push_back(q);
  }
  return s;
}

}  // namespace certigeo::bench
