// Shared helpers for the sdp tests.
#pragma once

#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "sdp/problem.h"

namespace certigeo::sdp::testing {

/// RNG seeded from the running test's name, so every test is reproducible on its own.
inline std::mt19937_64 TestRng() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  return std::mt19937_64(std::hash<std::string>{}(name));
}

/// min y s.t. y - 1 >= 0 (PSD 1x1); value 1.
inline ConicProblem OneByOneProblem() {
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 1}};
  p.c = Eigen::VectorXd::Ones(1);
  p.A0.Add(0, 0, 0, 1.0);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 1.0);
  return p;
}

}  // namespace certigeo::sdp::testing
