#include "problems/relative_pose/relaxation.h"

#include <algorithm>
#include <cmath>

#include "problems/common/orbitope_map.h"
#include "sdp/certificate.h"
#include "sdp/solver.h"

namespace certigeo::relative_pose {

sdp::ConicProblem BuildRelaxation(const RelativePoseData& data, int cell,
                                  const RelaxationOptions& options) {
  const int n = data.size();
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  const double eps = data.epsilon;
  const double M = options.faithful ? std::sqrt(2.0) : (options.use_lmi ? 1.0 - eps
                                                                        : std::sqrt(2.0) - eps);
  sdp::ConicProblem p;
  p.A.resize(9 + n);
  p.c = Eigen::VectorXd::Zero(9 + n);
  for (int i = 0; i < n; ++i) p.c[9 + i] = 1.0;
  int block = 0;
  if (options.use_lmi) {
    // Z = sum y_i A_i - A0 >= 0 with A0 = -2 I: 2 I + L(E) and 2 I - L(E).
    for (double sign : {1.0, -1.0}) {
      p.cones.push_back({sdp::ConeKind::PSD, 4});
      problems::AddOrbitopeMap(block, 0, &p.A, sign);  // sign * L(E), variables 0..8
      for (int d = 0; d < 4; ++d) p.A0.Add(block, d, d, -2.0);
      ++block;
    }
    p.cones.push_back({sdp::ConeKind::PSD, 6});
    for (int d = 0; d < 6; ++d) p.A0.Add(block, d, d, -1.0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(block, r, 3 + c, 1.0);
    }
    ++block;
  } else {
    p.cones.push_back({sdp::ConeKind::SecondOrder, 10});  // (sqrt 2, e) in SOC
    p.A0.Add(block, 0, 0, -std::sqrt(2.0));
    for (int k = 0; k < 9; ++k) p.A[k].Add(block, 1 + k, 1 + k, 1.0);
    ++block;
  }
  const int lp = block;
  p.cones.push_back({sdp::ConeKind::Nonnegative, 4 * n + 1 + 2 * 8});
  int row = 0;
  for (int i = 0; i < n; ++i) {
    // z_i >= 0, 1 - z_i >= 0, eps + M z_i -+ a_i.e >= 0.
    p.A[9 + i].Add(lp, row, row, 1.0);
    ++row;
    p.A[9 + i].Add(lp, row, row, -1.0);
    p.A0.Add(lp, row, row, -1.0);
    ++row;
    for (double sign : {1.0, -1.0}) {
      p.A[9 + i].Add(lp, row, row, M);
      p.A0.Add(lp, row, row, -eps);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) p.A[3 * r + c].Add(lp, row, row, -sign * f2[i][r] * f1[i][c]);
      }
      ++row;
    }
  }
  p.A[cell].Add(lp, row, row, 1.0);  // E_cell >= sqrt(2)/3
  p.A0.Add(lp, row, row, std::sqrt(2.0) / 3.0);
  ++row;
  for (int k = 0; k < 9; ++k) {
    if (k == cell) continue;
    for (double sign : {1.0, -1.0}) {  // E_cell -+ E_k >= 0
      p.A[cell].Add(lp, row, row, 1.0);
      p.A[k].Add(lp, row, row, -sign);
      ++row;
    }
  }
  p.Normalize();
  return p;
}

RootBound SolveRootRelaxation(const RelativePoseData& data, const RelaxationOptions& options) {
  RootBound out;
  const int n = data.size();
  int bound = 0;
  for (int cell = 0; cell < 9; ++cell) {
    const sdp::ConicProblem p = BuildRelaxation(data, cell, options);
    // Every feasible y has |E_jk| <= ||E||_F <= sqrt(2) (the LMI gives ||E||_2 <= 1, the no-LMI
    // cone ||E||_F <= sqrt(2)) and 0 <= z <= 1: with that box the safe lower bound is a proof.
    sdp::Settings settings;
    settings.y_bound = std::sqrt(2.0) * (1.0 + 1e-6);
    const sdp::Solution s = sdp::Solve(p, settings);
    ++out.sdp_solves;
    if (sdp::MayDiscardAsInfeasible(s, settings)) continue;  // the cell holds no E at all
    if (!sdp::IsOptimal(s.status)) {
      ++out.sdp_failures;
      bound = n;
      continue;
    }
    // At least ceil(lb - tol) outliers in this cell.
    const double lb = std::max(0.0, s.cert.safe_lower_bound);
    const int outliers = static_cast<int>(std::ceil(lb - 1e-6));
    bound = std::max(bound, n - std::max(0, outliers));
  }
  out.upper_bound = bound;
  return out;
}

}  // namespace certigeo::relative_pose
