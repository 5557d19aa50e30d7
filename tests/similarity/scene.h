// Synthetic similarity scenes with planted outliers (COLMAP GenerateTestData style).
#pragma once

#include <functional>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "problems/similarity/similarity_data.h"

namespace certigeo::similarity::testing {

inline std::mt19937_64 TestRng() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::mt19937_64(std::hash<std::string>{}(std::string(info->test_suite_name()) + "." +
                                                  info->name()));
}

inline SimilarityModel RandomSimilarity(std::mt19937_64& rng, double smin = 0.2, double smax = 5.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> ls(std::log(smin), std::log(smax));
  SimilarityModel m;
  m.R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
  m.scale = std::exp(ls(rng));
  m.t = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0;
  return m;
}

struct Scene {
  SimilarityData data;
  SimilarityModel truth;
  std::vector<int> inliers;  // planted, ascending
};

/// n points uniform in a cube of side 2; the first round(n (1 - outlier_ratio)) are inliers with
/// noise well inside epsilon; outliers are moved far (uniform in a box 20x larger).
inline Scene PlantedScene(std::mt19937_64& rng, int n, double outlier_ratio, double epsilon = 0.05) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scene s;
  s.truth = RandomSimilarity(rng);
  s.data.epsilon = epsilon;
  const int n_in = static_cast<int>(std::lround(n * (1.0 - outlier_ratio)));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    s.data.source.push_back(p);
    Eigen::Vector3d q = s.truth.Apply(p);
    if (i < n_in) {
      Eigen::Vector3d noise(u(rng), u(rng), u(rng));
      q += noise.normalized() * (0.3 * epsilon * std::abs(u(rng)));
      s.inliers.push_back(i);
    } else {
      q = s.truth.t + 20.0 * s.truth.scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    s.data.target.push_back(q);
  }
  return s;
}

}  // namespace certigeo::similarity::testing
