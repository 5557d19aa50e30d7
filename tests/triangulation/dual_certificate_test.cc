// The dual-certificate machinery against the full SDP: the multipliers' bound is valid for any
// y, and at a tight problem's optimum it equals the SDP's optimal value.
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "problems/triangulation/dual_certificate.h"
#include "problems/triangulation/geometry.h"
#include "problems/triangulation/refine.h"
#include "problems/triangulation/relaxations.h"
#include "problems/triangulation/triangulation.h"
#include "sdp/solver.h"

namespace certigeo::triangulation {
namespace {

struct Case {
  Relaxation r;
  int n;
  int outliers;
};

TEST(DualCertificate, AgreesWithTheFullSdp) {
  for (const Case c : {Case{Relaxation::RT, 6, 1}, Case{Relaxation::TF, 4, 0},
                       Case{Relaxation::RTF, 3, 0}}) {
    const SyntheticTrack tr = MakeSyntheticTrack(c.n, c.outliers, 3.0, 77);
    const internal::ScaledScene s = internal::MakeScaledScene(tr.problem);
    const internal::Qcqp q = internal::BuildQcqp(s, c.r, false);
    const sdp::ConicProblem conic = internal::ToConic(q);
    const sdp::Solution sol = sdp::Solve(conic);
    ASSERT_TRUE(sdp::IsOptimal(sol.status)) << RelaxationName(c.r);
    const double sdp_value = -sol.cert.primal_obj;

    const bool robust = internal::IsRobust(c.r);
    const Eigen::Vector3d X = internal::PolishCandidate(tr.problem, robust, tr.truth, {});
    std::vector<int> inl;
    if (robust) {
      TlsCost(tr.problem, X, &inl);
    } else {
      for (int i = 0; i < c.n; ++i) inl.push_back(i);
    }
    const Eigen::VectorXd z = internal::LiftPoint(s, c.r, X, inl);
    const Eigen::VectorXd w =
        q.V.cols() > 0 ? Eigen::VectorXd(Eigen::MatrixXd(q.V).transpose() * z) : z;
    const internal::MultiplierBound mb = internal::CertifyCandidate(conic, w, &sol.y, 100.0);
    ASSERT_TRUE(mb.valid);
    EXPECT_LT(mb.kkt_residual, 1e-7);
    EXPECT_GT(mb.min_eig, -1e-9);
    // Tight: the candidate's cost, the KKT bound and the SDP optimum coincide.
    EXPECT_NEAR(mb.bound, q.cost.Quadratic(z), 1e-7) << RelaxationName(c.r);
    EXPECT_NEAR(mb.bound, sdp_value, 1e-6 * (1.0 + std::abs(sdp_value))) << RelaxationName(c.r);

    // Any multipliers give a valid (smaller) bound.
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 0.1);
    Eigen::VectorXd y = sol.y;
    for (int k = 0; k < y.size(); ++k) y(k) += g(rng);
    const internal::MultiplierBound perturbed =
        internal::BoundFromMultipliers(conic, y, 100.0, nullptr);
    ASSERT_TRUE(perturbed.valid);
    EXPECT_LE(perturbed.bound, sdp_value + 1e-9);
  }
}

// The fast path's search: no multipliers given, only the candidate.  The least-norm multipliers
// are not PSD at these sizes; the alternating projections must find ones that are, and the
// bound they give must be valid (never above the SDP optimum) and equal to the candidate's cost.
// RTF is given its constraints with the dependent rows kept, as the fast path does.  Seed 91 is
// also a solver regression: its RTF n = 4 SDP once stopped with "no progress" (the relative
// gap stays near 1 while the objectives cross zero; CSDP solves it, optimum -1.00048).
TEST(DualCertificate, MultiplierSearchCertifiesWithoutTheSdp) {
  for (const Case c : {Case{Relaxation::RT, 20, 6}, Case{Relaxation::RT, 30, 10},
                       Case{Relaxation::RTF, 4, 1}}) {
    SCOPED_TRACE(std::string(RelaxationName(c.r)) + " n=" + std::to_string(c.n));
    const SyntheticTrack tr = MakeSyntheticTrack(c.n, c.outliers, 3.0, 91);
    const internal::ScaledScene s = internal::MakeScaledScene(tr.problem);
    const internal::Qcqp q = internal::BuildQcqp(s, c.r, false);
    const sdp::Solution sol = sdp::Solve(internal::ToConic(q));
    ASSERT_TRUE(sdp::IsOptimal(sol.status)) << sdp::ToString(sol.status) << " " << sol.message;
    const double sdp_value = -sol.cert.primal_obj;

    const Eigen::Vector3d X = internal::PolishCandidate(tr.problem, true, tr.truth, {});
    std::vector<int> inl;
    TlsCost(tr.problem, X, &inl);
    const Eigen::VectorXd z = internal::LiftPoint(s, c.r, X, inl);
    const Eigen::VectorXd w =
        q.V.cols() > 0 ? Eigen::VectorXd(Eigen::MatrixXd(q.V).transpose() * z) : z;
    const double cost = q.cost.Quadratic(z);
    // As the solver's fast path: dependent rows kept, RTF's cheirality inequalities left out
    // (a weaker relaxation, so its bound stays below the full SDP's value checked below).
    const sdp::ConicProblem with_dependent =
        internal::ToConic(q, /*drop_dependent_rows=*/false, /*with_cheirality=*/false);
    const internal::MultiplierBound least_norm =
        internal::CertifyCandidate(with_dependent, w, nullptr, 100.0, 0);
    const internal::MultiplierBound searched =
        internal::CertifyCandidate(with_dependent, w, nullptr, 100.0, 60, cost * (1.0 - 1e-6));
    ASSERT_TRUE(searched.valid);
    EXPECT_GE(searched.bound, least_norm.bound);
    EXPECT_LE(searched.bound, sdp_value + 1e-7 * (1.0 + std::abs(sdp_value)));
    EXPECT_NEAR(searched.bound, cost, 1e-5 * (1.0 + cost));
  }
}

}  // namespace
}  // namespace certigeo::triangulation
