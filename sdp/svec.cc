#include "sdp/svec.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sdp/dense_la.h"

namespace certigeo::sdp::internal {

namespace {

long SvecSize(const Cone& cone) {
  const long n = cone.dim;
  return cone.kind == ConeKind::PSD ? n * (n + 1) / 2 : n;
}

// Calls f(var, svec index, value) for every stored entry of every A_i, as SvecConstraintRows
// lays them out.
template <typename F>
void ForEachSvecEntry(const ConicProblem& p, F&& f) {
  std::vector<long> offset(p.cones.size() + 1, 0);
  for (size_t k = 0; k < p.cones.size(); ++k) offset[k + 1] = offset[k] + SvecSize(p.cones[k]);
  for (int i = 0; i < p.num_vars(); ++i) {
    for (const auto& part : p.A[i].parts) {
      const bool psd = p.cones[part.block].kind == ConeKind::PSD;
      for (const auto& e : part.entries) {
        const int lo = std::min(e.row, e.col), hi = std::max(e.row, e.col);
        const long idx = psd ? offset[part.block] + static_cast<long>(hi) * (hi + 1) / 2 + lo
                             : offset[part.block] + e.row;
        f(i, idx, psd && lo != hi ? std::sqrt(2.0) * e.value : e.value);
      }
    }
  }
}

}  // namespace

long SvecDimension(const std::vector<Cone>& cones) {
  long dim = 0;
  for (const auto& cone : cones) dim += SvecSize(cone);
  return dim;
}

Eigen::SparseMatrix<double> SvecConstraintRows(const ConicProblem& p) {
  std::vector<Eigen::Triplet<double>> trip;
  ForEachSvecEntry(p, [&trip](int i, long idx, double v) { trip.emplace_back(i, idx, v); });
  Eigen::SparseMatrix<double> S(p.num_vars(), SvecDimension(p.cones));
  S.setFromTriplets(trip.begin(), trip.end());
  return S;
}

bool GramIsDense(const ConicProblem& p) {
  double nnz = 0.0;
  for (const auto& a : p.A) {
    for (const auto& part : a.parts) nnz += static_cast<double>(part.entries.size());
  }
  const double cells =
      static_cast<double>(p.num_vars()) * static_cast<double>(SvecDimension(p.cones));
  return cells >= 4096.0 && cells <= 4.0 * 1024 * 1024 && 10.0 * nnz >= cells;
}

Eigen::MatrixXd DenseGram(const ConicProblem& p) {
  const int m = p.num_vars();
  const int dim = static_cast<int>(SvecDimension(p.cones));
  Eigen::MatrixXd St = Eigen::MatrixXd::Zero(dim, m);  // column i = row i of S
  ForEachSvecEntry(p, [&St](int i, long idx, double v) { St(idx, i) += v; });
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  SyrkUpperTrans(m, dim, 1.0, St.data(), std::max(1, dim), 0.0, G.data(), std::max(1, m));
  for (int j = 0; j < m; ++j) {
    for (int i = j + 1; i < m; ++i) G(i, j) = G(j, i);
  }
  return G;
}

}  // namespace certigeo::sdp::internal
