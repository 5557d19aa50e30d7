#include "problems/similarity/relaxation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace certigeo::similarity {

std::vector<double> BigM(const SimilarityData& data, const std::vector<int>& anchors) {
  // With inlier k: ||S u_i + t - v_i|| <= ||S (u_i - u_k)|| + eps + ||v_k - v_i||, and
  // ||S x|| <= alpha |x| <= scale_max |x| on the relaxed set (S/alpha in conv SO(3)).
  const int n = data.size();
  std::vector<double> m(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double best = anchors.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    auto term = [&](int k) {
      return data.scale_max * (data.source[i] - data.source[k]).norm() +
             (data.target[i] - data.target[k]).norm();
    };
    if (anchors.empty()) {
      for (int k = 0; k < n; ++k) best = std::max(best, term(k));
    } else {
      for (int k : anchors) best = std::min(best, term(k));
    }
    m[i] = best * (1.0 + 1e-9) + 1e-12;  // round-off margin: M must never cut a true solution
  }
  return m;
}

double TranslationBound(const SimilarityData& data, int i, double radius) {
  return radius + data.scale_max * data.source[i].norm() + data.target[i].cwiseAbs().maxCoeff();
}

sdp::ConicProblem BuildRelaxation(const SimilarityData& data, const std::vector<bnb::Fix>& state,
                                  const RelaxationOptions& options, RelaxationLayout* layout) {
  const int n = data.size();
  layout->z_var.assign(n, -1);
  int m = 13;
  std::vector<int> inliers;
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::Free) layout->z_var[i] = m++;
    if (state[i] == bnb::Fix::Zero) inliers.push_back(i);
  }
  const std::vector<double> big_m = BigM(data, inliers);
  const double global_m = [&] {
    double g = 0.0;
    for (double v : big_m) g = std::max(g, v);
    return (g + data.epsilon) * (g + data.epsilon);
  }();

  sdp::ConicProblem p;
  p.A.resize(m);
  p.c = Eigen::VectorXd::Zero(m);
  int block = 0;
  if (options.use_lmi) {
    p.cones.push_back({sdp::ConeKind::PSD, 4});
    AddOrbitopeMap(block, layout->s_var, &p.A);
    for (int d = 0; d < 4; ++d) p.A[layout->alpha_var].Add(block, d, d, 1.0);
    ++block;
  }
  // Box rows: alpha - smin, smax - alpha, z, 1 - z.
  const int nfree = m - 13;
  const int lp = block++;
  p.cones.push_back({sdp::ConeKind::Nonnegative, 2 + 2 * nfree});
  p.A[layout->alpha_var].Add(lp, 0, 0, 1.0);
  p.A0.Add(lp, 0, 0, data.scale_min);
  p.A[layout->alpha_var].Add(lp, 1, 1, -1.0);
  p.A0.Add(lp, 1, 1, -data.scale_max);
  for (int k = 0; k < nfree; ++k) {
    p.A[13 + k].Add(lp, 2 + 2 * k, 2 + 2 * k, 1.0);
    p.A[13 + k].Add(lp, 3 + 2 * k, 3 + 2 * k, -1.0);
    p.A0.Add(lp, 3 + 2 * k, 3 + 2 * k, -1.0);
    p.c[13 + k] = 1.0;
  }
  // Residual cones.
  const bool faithful = options.formulation == Formulation::Faithful;
  for (int i = 0; i < n; ++i) {
    if (state[i] == bnb::Fix::One) continue;
    const int b = block++;
    // Block b is new, so AddInOrder, not Add(): Add() searched every earlier part for b,
    // quadratic in the residual cones (4% of `certigeo bench similarity`'s samples).
    // Row/column where the residual r_i = S u_i + t - v_i sits, and where the radius sits.
    const int radius = faithful ? 3 : 0;
    auto res_entry = [&](int r) { return faithful ? std::pair{r, 3} : std::pair{r + 1, r + 1}; };
    p.cones.push_back({faithful ? sdp::ConeKind::PSD : sdp::ConeKind::SecondOrder, 4});
    for (int r = 0; r < 3; ++r) {
      const auto [row, col] = res_entry(r);
      for (int c = 0; c < 3; ++c) {
        p.A[layout->s_var + 3 * r + c].AddInOrder(b, row, col, data.source[i][c]);
      }
      p.A[layout->t_var + r].AddInOrder(b, row, col, 1.0);
      p.A0.AddInOrder(b, row, col, data.target[i][r]);
      if (faithful) p.A0.AddInOrder(b, r, r, -1.0);
    }
    p.A0.AddInOrder(b, radius, radius, faithful ? -data.epsilon * data.epsilon : -data.epsilon);
    if (layout->z_var[i] >= 0) {
      p.A[layout->z_var[i]].AddInOrder(b, radius, radius, faithful ? global_m : big_m[i]);
    }
  }
  // |y|_inf on the feasible set: alpha <= scale_max; S in alpha conv SO(3), so |S_ij| <= alpha
  // and ||S u|| <= alpha |u|; 0 <= z <= 1; and any one residual cone bounds t:
  // |t|_inf <= ||S u_i + t - v_i|| + ||S u_i|| + |v_i|_inf <= radius_i + scale_max |u_i| + |v_i|.
  layout->y_bound = 0.0;
  if (options.use_lmi) {
    double t_bound = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (state[i] == bnb::Fix::One) continue;
      const double m_i = layout->z_var[i] >= 0 ? (faithful ? global_m : big_m[i]) : 0.0;
      const double radius = faithful ? std::sqrt(data.epsilon * data.epsilon + m_i)
                                     : data.epsilon + m_i;
      t_bound = std::min(t_bound, TranslationBound(data, i, radius));
    }
    if (std::isfinite(t_bound)) {
      // A relative margin for the rounding of this arithmetic; a looser bound only weakens
      // the charge on round-off-sized residuals.
      layout->y_bound = (1.0 + 1e-6) * std::max({1.0, data.scale_max, t_bound});
    }
  }
  p.Normalize();
  return p;
}

}  // namespace certigeo::similarity
