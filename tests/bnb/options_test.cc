#include "bnb/options.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bnb/branch_and_bound.h"
#include "tests/bnb/toy_problems.h"

namespace certigeo::bnb {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Options, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(Options{}.Validate(&why)) << why;
  EXPECT_TRUE(Options{}.Validate(nullptr));
}

TEST(Options, RejectsBadValues) {
  const std::vector<std::pair<std::string, void (*)(Options&)>> cases = {
      {"abs_gap", [](Options& o) { o.abs_gap = -1e-3; }},
      {"abs_gap", [](Options& o) { o.abs_gap = kNaN; }},
      {"rel_gap", [](Options& o) { o.rel_gap = -0.1; }},
      {"rel_gap", [](Options& o) { o.rel_gap = kInf; }},
      {"optimality_tol", [](Options& o) { o.optimality_tol = -1.0; }},
      {"max_nodes", [](Options& o) { o.max_nodes = -5; }},
      {"time_limit_s", [](Options& o) { o.time_limit_s = -1.0; }},
      {"time_limit_s", [](Options& o) { o.time_limit_s = kInf; }},
      {"optimality_tol", [](Options& o) { o.optimality_tol = kNaN; }},
      {"num_threads", [](Options& o) { o.num_threads = -2; }},
      {"batch_size", [](Options& o) { o.batch_size = 0; }},
      {"max_retries", [](Options& o) { o.max_retries = -1; }},
      {"progress_interval_s", [](Options& o) { o.progress_interval_s = -0.5; }},
  };
  for (const auto& [field, spoil] : cases) {
    Options o;
    spoil(o);
    std::string why;
    EXPECT_FALSE(o.Validate(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_FALSE(o.Validate(nullptr));
  }
}

TEST(Options, SolveRejectsInvalidInput) {
  const toy::Knapsack problem({1.0, 2.0}, {1.0, 1.0}, 1.5);
  Options bad;
  bad.batch_size = 0;
  const auto r = Solve(problem, bad);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(r.message.find("batch_size"), std::string::npos);
  EXPECT_EQ(r.stats.nodes_explored, 0);

  Incumbent<double> wrong_size{-1.0, 0.0, {1}};
  EXPECT_EQ(Solve(problem, Options{}, wrong_size).status, Status::InvalidInput);
  Incumbent<double> not_binary{-1.0, 0.0, {2, 0}};
  EXPECT_EQ(Solve(problem, Options{}, not_binary).status, Status::InvalidInput);
  Incumbent<double> nan_value{std::numeric_limits<double>::quiet_NaN(), 0.0, {1, 0}};
  EXPECT_EQ(Solve(problem, Options{}, nan_value).status, Status::InvalidInput);

  const auto ok = Solve(problem, Options{});
  EXPECT_EQ(ok.status, Status::Optimal) << ok.BriefReport();
  EXPECT_EQ(ok.upper_bound, -2.0);
  EXPECT_NE(ok.BriefReport().find("Optimal"), std::string::npos);
}

}  // namespace
}  // namespace certigeo::bnb
