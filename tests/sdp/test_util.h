// Shared helpers for the sdp tests.
#pragma once

#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace certigeo::sdp::testing {

/// RNG seeded from the running test's name, so every test is reproducible on its own.
inline std::mt19937_64 TestRng() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  return std::mt19937_64(std::hash<std::string>{}(name));
}

}  // namespace certigeo::sdp::testing
