#include "problems/absolute_pose/relaxation.h"

#include <algorithm>
#include <cmath>

namespace certigeo::absolute_pose {

namespace {

// One LP row: sum_k coef_k y_k - rhs >= 0.
struct Row {
  std::vector<std::pair<int, double>> coef;
  double rhs = 0.0;
};

// The cut h'Rg - c + (1 + c) (z_a + z_b) >= 0 (z indices -1 for fixed inliers).
Row CutRow(const PairCut& cut, int za, int zb) {
  Row row;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) row.coef.push_back({3 * r + c, cut.h[r] * cut.g[c]});
  }
  if (za >= 0) row.coef.push_back({za, 1.0 + cut.c});
  if (zb >= 0) row.coef.push_back({zb, 1.0 + cut.c});
  row.rhs = cut.c;
  return row;
}

}  // namespace

sdp::ConicProblem BuildRelaxation(const AbsolutePoseData& data, const PoseGeometry& geo,
                                  const std::vector<bnb::Fix>& state,
                                  const RelaxationOptions& options, RelaxationLayout* layout) {
  const int n = data.size();
  layout->z_var.assign(n, -1);
  int m = 12;
  std::vector<int> fixed_in, free_pts;
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::Free) {
      layout->z_var[i] = m++;
      free_pts.push_back(i);
    }
    if (state[i] == bnb::Fix::Zero) fixed_in.push_back(i);
  }
  double global_m = 0.0;
  for (double v : geo.big_m) global_m = std::max(global_m, v);

  // Pair cuts.
  std::vector<Row> rows;
  if (options.use_pair_cuts) {
    PairCut cut;
    int fixed_pairs = 0;
    for (size_t a = 0; a < fixed_in.size() && fixed_pairs < options.max_fixed_pairs; ++a) {
      for (size_t b = a + 1; b < fixed_in.size() && fixed_pairs < options.max_fixed_pairs; ++b) {
        if (MakePairCut(data, geo, fixed_in[a], fixed_in[b], &cut)) {
          rows.push_back(CutRow(cut, -1, -1));
          ++fixed_pairs;
        }
      }
    }
    for (int i : free_pts) {
      int anchors = 0;
      for (size_t a = 0; a < fixed_in.size() && anchors < options.anchors_per_free; ++a) {
        if (MakePairCut(data, geo, fixed_in[a], i, &cut)) {
          rows.push_back(CutRow(cut, -1, layout->z_var[i]));
          ++anchors;
        }
      }
    }
    if (options.partners_per_free > 0 && free_pts.size() >= 2) {
      // Partners with the widest bearing angle give the strongest cuts.
      for (size_t a = 0; a < free_pts.size(); ++a) {
        const int i = free_pts[a];
        std::vector<std::pair<double, int>> by_angle;
        for (size_t b = 0; b < free_pts.size(); ++b) {
          if (b != a) by_angle.push_back({geo.bearing[i].dot(geo.bearing[free_pts[b]]), free_pts[b]});
        }
        const int k = std::min<int>(options.partners_per_free, static_cast<int>(by_angle.size()));
        std::partial_sort(by_angle.begin(), by_angle.begin() + k, by_angle.end());
        for (int q = 0; q < k; ++q) {
          const int j = by_angle[q].second;
          if (MakePairCut(data, geo, i, j, &cut)) {
            rows.push_back(CutRow(cut, layout->z_var[i], layout->z_var[j]));
          }
        }
      }
    }
  }

  sdp::ConicProblem p;
  p.A.resize(m);
  p.c = Eigen::VectorXd::Zero(m);
  int block = 0;
  if (options.use_lmi) {
    p.cones.push_back({sdp::ConeKind::PSD, 4});
    AddRotationOrbitope(block, layout->r_var, &p.A);
    for (int d = 0; d < 4; ++d) p.A0.Add(block, d, d, -1.0);
    ++block;
  }
  if (data.prior_R && data.max_rotation_deg < 180.0) {
    // R0'R + R'R0 - 2 cos(theta) I >= 0; entry (a, b) = sum_k R0(k,a) R(k,b) + R0(k,b) R(k,a).
    const Eigen::Matrix3d& R0 = *data.prior_R;
    p.cones.push_back({sdp::ConeKind::PSD, 3});
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        for (int k = 0; k < 3; ++k) {
          p.A[layout->r_var + 3 * k + b].Add(block, a, b, R0(k, a));
          p.A[layout->r_var + 3 * k + a].Add(block, a, b, R0(k, b));
        }
      }
      // Strictly inside the true bound by a hair in the safe direction (looser).
      p.A0.Add(block, a, a, 2.0 * std::cos(data.max_rotation_deg * M_PI / 180.0) - 1e-9);
    }
    ++block;
  }
  // LP block: R box (18 rows), z box (2 per free), cuts.
  const int nfree = static_cast<int>(free_pts.size());
  const int lp = block++;
  p.cones.push_back({sdp::ConeKind::Nonnegative, 18 + 2 * nfree + static_cast<int>(rows.size())});
  int row = 0;
  for (int k = 0; k < 9; ++k) {
    p.A[layout->r_var + k].Add(lp, row, row, 1.0);
    p.A0.Add(lp, row, row, -1.0);
    ++row;
    p.A[layout->r_var + k].Add(lp, row, row, -1.0);
    p.A0.Add(lp, row, row, -1.0);
    ++row;
  }
  for (int i : free_pts) {
    const int z = layout->z_var[i];
    p.A[z].Add(lp, row, row, 1.0);
    ++row;
    p.A[z].Add(lp, row, row, -1.0);
    p.A0.Add(lp, row, row, -1.0);
    ++row;
    p.c[z] = 1.0;
  }
  for (const Row& r : rows) {
    for (const auto& [var, coef] : r.coef) p.A[var].Add(lp, row, row, coef);
    p.A0.Add(lp, row, row, r.rhs);
    ++row;
  }
  // Camera-centre ball: (r, t + R c0) in SOC(4).
  {
    const int b = block++;
    p.cones.push_back({sdp::ConeKind::SecondOrder, 4});
    p.A0.Add(b, 0, 0, -geo.domain.radius);
    for (int r = 0; r < 3; ++r) {
      p.A[layout->t_var + r].Add(b, r + 1, r + 1, 1.0);
      for (int c = 0; c < 3; ++c) {
        p.A[layout->r_var + 3 * r + c].Add(b, r + 1, r + 1, geo.domain.center[c]);
      }
    }
  }
  // Pixel cones: (eps q_3 + M z, A q) in SOC(3), q = R X + t.  Each block b is new, so
  // AddInOrder: Add() would search every earlier part for b, quadratic in the points.
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::One) continue;
    const int b = block++;
    p.cones.push_back({sdp::ConeKind::SecondOrder, 3});
    const Eigen::Vector3d& X = data.points[i];
    const Eigen::Matrix<double, 2, 3>& Ai = geo.A[i];
    for (int r = 0; r < 3; ++r) {
      // q_r = sum_c R(r,c) X_c + t_r; row 0 takes eps q_2, rows 1-2 take (A q).
      auto add_q = [&](int var, double scale) {
        if (r == 2) p.A[var].AddInOrder(b, 0, 0, data.epsilon * scale);
        for (int a = 0; a < 2; ++a) p.A[var].AddInOrder(b, a + 1, a + 1, Ai(a, r) * scale);
      };
      for (int c = 0; c < 3; ++c) add_q(layout->r_var + 3 * r + c, X[c]);
      add_q(layout->t_var + r, 1.0);
    }
    if (layout->z_var[i] >= 0) {
      p.A[layout->z_var[i]].AddInOrder(b, 0, 0, options.faithful ? global_m : geo.big_m[i]);
    }
  }
  // |y|_inf on the feasible set: |R_rc| <= 1 (box rows), so ||R||_2 <= ||R||_F <= 3; the ball
  // gives |t|_inf <= r + ||R c0|| <= r + 3 |c0|; 0 <= z <= 1.  A relative margin covers the
  // rounding of this arithmetic.
  layout->y_bound = (1.0 + 1e-6) * std::max(1.0, geo.domain.radius + 3.0 * geo.domain.center.norm());
  p.Normalize();
  return p;
}

}  // namespace certigeo::absolute_pose
