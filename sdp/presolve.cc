#include "sdp/presolve.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "sdp/svec.h"

namespace certigeo::sdp::internal {

bool FindIndependentConstraints(const ConicProblem& problem, std::vector<int>* keep) {
  const int m = problem.num_vars();
  const long dim = SvecDimension(problem.cones);
  if (m == 0 || (m > kPresolveMaxVars && m <= dim) || m > kPresolveMaxDependentVars) return false;
  Eigen::MatrixXd G = GramMatrix(problem);
  // Pivoted Cholesky, G(piv, piv) = L L': stop when the largest remaining pivot is negligible.
  std::vector<int> piv(m);
  for (int i = 0; i < m; ++i) piv[i] = i;
  const double scale = G.diagonal().maxCoeff();
  if (!(scale > 0.0)) return false;
  const double tiny = 1e-12 * scale;
  int rank = 0;
  for (; rank < m; ++rank) {
    int best = rank;
    for (int i = rank + 1; i < m; ++i) {
      if (G(i, i) > G(best, best)) best = i;
    }
    if (!(G(best, best) > tiny)) break;
    if (best != rank) {
      G.row(rank).swap(G.row(best));
      G.col(rank).swap(G.col(best));
      std::swap(piv[rank], piv[best]);
    }
    const double d = std::sqrt(G(rank, rank));
    G(rank, rank) = d;
    G.col(rank).tail(m - rank - 1) /= d;
    // The trailing block is updated in full (both triangles), so later symmetric swaps stay
    // consistent; columns < rank hold L below the diagonal.
    const int rest = m - rank - 1;
    for (int j = rank + 1; j < m; ++j) {
      G.col(j).tail(rest) -= G(j, rank) * G.col(rank).tail(rest);
    }
  }
  if (rank == m) return false;
  // Consistency: c_k = alpha' c_I where A_k = sum alpha_j A_j over the independent set I.
  // G_kI = alpha' L11 L11' and G_kI = L21(k, :) L11', so L11' alpha = L21(k, :)'.
  const Eigen::MatrixXd L11 = G.topLeftCorner(rank, rank).triangularView<Eigen::Lower>();
  Eigen::VectorXd cI(rank);
  for (int j = 0; j < rank; ++j) cI[j] = problem.c[piv[j]];
  for (int t = rank; t < m; ++t) {
    Eigen::VectorXd l21 = G.row(t).head(rank).transpose();
    const Eigen::VectorXd alpha =
        L11.triangularView<Eigen::Lower>().transpose().solve(l21);
    const double ck = problem.c[piv[t]];
    const double combo = alpha.dot(cI);
    const double size = std::abs(ck) + alpha.cwiseAbs().dot(cI.cwiseAbs());
    if (!(std::abs(ck - combo) <= 1e-9 * (1.0 + size))) return false;
  }
  keep->assign(piv.begin(), piv.begin() + rank);
  std::sort(keep->begin(), keep->end());
  return true;
}

ConicProblem RestrictVariables(const ConicProblem& problem, const std::vector<int>& keep) {
  ConicProblem out;
  out.cones = problem.cones;
  out.A0 = problem.A0;
  out.c.resize(static_cast<Eigen::Index>(keep.size()));
  out.A.reserve(keep.size());
  for (size_t j = 0; j < keep.size(); ++j) {
    out.c[static_cast<Eigen::Index>(j)] = problem.c[keep[j]];
    out.A.push_back(problem.A[keep[j]]);
  }
  return out;
}

}  // namespace certigeo::sdp::internal
