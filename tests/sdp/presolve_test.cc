// Presolve of linearly dependent equality constraints (sdp/presolve.h).
#include <gtest/gtest.h>

#include "sdp/builders.h"
#include "sdp/certificate.h"
#include "sdp/presolve.h"
#include "sdp/solver.h"

namespace certigeo::sdp {
namespace {

// min <C, X> over a 3x3 PSD block with tr(X) = 1, X_01 = 0.1 and a third constraint that is
// twice the first minus the second (consistent when its right-hand side is 2 * 1 - 0.1), plus
// `delta` at (2, 2) (nearly dependent when delta is tiny but nonzero).
ConicProblem DependentProblem(double third_rhs, double delta = 0.0) {
  SparseBlockMatrix C, A1, A2, A3;
  C.Add(0, 0, 0, 2.0);
  C.Add(0, 0, 2, -1.0);
  C.Add(0, 1, 1, 1.5);
  C.Add(0, 2, 2, 3.0);
  for (int i = 0; i < 3; ++i) A1.Add(0, i, i, 1.0);
  A2.Add(0, 0, 1, 0.5);  // <A2, X> = X_01 (both triangles)
  for (int i = 0; i < 3; ++i) A3.Add(0, i, i, 2.0);
  A3.Add(0, 0, 1, -0.5);  // A3 = 2 A1 - A2
  if (delta != 0.0) A3.Add(0, 2, 2, delta);
  Eigen::VectorXd b(3);
  b << 1.0, 0.1, third_rhs;
  return FromStandardForm({{ConeKind::PSD, 3}}, C, {A1, A2, A3}, b);
}

TEST(Presolve, FindsConsistentDependentConstraint) {
  std::vector<int> keep;
  ASSERT_TRUE(internal::FindIndependentConstraints(DependentProblem(2.0 * 1.0 - 0.1), &keep));
  EXPECT_EQ(keep.size(), 2u);
  // Independent constraints, and an inconsistent combination, are left alone.
  EXPECT_FALSE(internal::FindIndependentConstraints(DependentProblem(5.0), &keep));
  ConicProblem independent = DependentProblem(1.9);
  independent.A.pop_back();
  independent.c.conservativeResize(2);
  EXPECT_FALSE(internal::FindIndependentConstraints(independent, &keep));
}

TEST(Presolve, SolvesDependentProblemToTheSameOptimum) {
  const ConicProblem dependent = DependentProblem(1.9);
  ConicProblem independent = dependent;
  independent.A.pop_back();
  independent.c.conservativeResize(2);
  const Solution a = Solve(dependent);
  const Solution b = Solve(independent);
  ASSERT_EQ(a.status, Status::Solved) << a.message;
  ASSERT_EQ(b.status, Status::Solved) << b.message;
  EXPECT_NE(a.message.find("presolve"), std::string::npos) << a.message;
  EXPECT_NEAR(a.cert.primal_obj, b.cert.primal_obj, 1e-7 * (1.0 + std::abs(b.cert.primal_obj)));
  ASSERT_EQ(a.y.size(), 3);  // y is returned in the caller's variables
  std::string why;
  EXPECT_TRUE(VerifyCertificate(dependent, a, Settings(), &why)) << why;
}

TEST(Presolve, InconsistentDependentConstraintIsInfeasible) {
  // A3 = 2 A1 - A2 but b3 != 2 b1 - b2: no X satisfies the equalities, (D) is infeasible and
  // the ray y = (2, -1, -1) scaled proves it.
  const ConicProblem p = DependentProblem(5.0);
  const Solution sol = Solve(p);
  EXPECT_EQ(sol.status, Status::DualInfeasible) << ToString(sol.status) << ": " << sol.message;
}

TEST(Presolve, NearlyDependentConstraintIsSolvedInFull) {
  // A3 = 2 A1 - A2 + delta E3: the dependence test passes it (pivot ~ delta^2 below 1e-12 of
  // the largest) and c3 is the least-squares combination of c1, c2, so the consistency test
  // passes too; but the reduced problem's X misses <A3, X> = c3 by ~delta |X|, above the
  // tolerance, so the full problem must be solved.
  const double delta = 2e-6;
  // Least-squares alpha with A3 ~ alpha1 A1 + alpha2 A2 (trace inner products; A1, A2 are
  // orthogonal): alpha1 = <A3, A1> / <A1, A1>, alpha2 = <A3, A2> / <A2, A2>.
  const double alpha1 = (6.0 + delta) / 3.0, alpha2 = -1.0;
  const ConicProblem p = DependentProblem(alpha1 * 1.0 + alpha2 * 0.1, delta);
  std::vector<int> keep;
  ASSERT_TRUE(internal::FindIndependentConstraints(p, &keep)) << "the test's premise";
  ASSERT_EQ(keep.size(), 2u);
  const Solution sol = Solve(p);
  ASSERT_TRUE(IsOptimal(sol.status)) << sol.message;
  EXPECT_NE(sol.message.find("presolve undone"), std::string::npos) << sol.message;
  std::string why;
  EXPECT_TRUE(VerifyCertificate(p, sol, Settings(), &why)) << why;
}

}  // namespace
}  // namespace certigeo::sdp
