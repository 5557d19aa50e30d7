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

namespace {

// Up to this many cells of S, S S' is formed densely whatever the density, by Eigen's product
// (no BLAS call, the same bits on every machine): the sparse product and the sparse LDL' cost
// more than the whole rest of a tiny solve (the 1x1 SDP: ~15% of a one-shot solve).
constexpr double kSmallGramCells = 4096.0;
// Above it, densely (one dsyrk) when at least this share of S is nonzero; 32 MB at most.
constexpr double kDenseGramShare = 0.1;
constexpr double kMaxDenseGramCells = 4.0 * 1024 * 1024;

double SvecCells(const ConicProblem& p) {
  return static_cast<double>(p.num_vars()) * static_cast<double>(SvecDimension(p.cones));
}

}  // namespace

bool GramIsDense(const ConicProblem& p) {
  const double cells = SvecCells(p);
  if (cells <= kSmallGramCells) return true;
  if (cells > kMaxDenseGramCells) return false;
  double nnz = 0.0;
  for (const auto& a : p.A) {
    for (const auto& part : a.parts) nnz += static_cast<double>(part.entries.size());
  }
  return nnz >= kDenseGramShare * cells;
}

Eigen::MatrixXd DenseGram(const ConicProblem& p) {
  const int m = p.num_vars();
  const int dim = static_cast<int>(SvecDimension(p.cones));
  Eigen::MatrixXd St = Eigen::MatrixXd::Zero(dim, m);  // column i = row i of S
  ForEachSvecEntry(p, [&St](int i, long idx, double v) { St(idx, i) += v; });
  if (SvecCells(p) <= kSmallGramCells) return St.transpose() * St;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  SyrkUpperTrans(m, dim, 1.0, St.data(), std::max(1, dim), 0.0, G.data(), std::max(1, m));
  for (int j = 0; j < m; ++j) {
    for (int i = j + 1; i < m; ++i) G(i, j) = G(j, i);
  }
  return G;
}

Eigen::MatrixXd GramMatrix(const ConicProblem& p) {
  return GramIsDense(p) ? DenseGram(p) : SparseGram(p);
}

Eigen::MatrixXd SparseGram(const ConicProblem& p) {
  const int m = p.num_vars();
  const long dim = SvecDimension(p.cones);
  // The entries bucketed by svec position (a counting sort), then every pair within a bucket:
  // the products of S S', without building S or a sparse product (rand22: 43 constraints of
  // three entries, ~10 us for SvecConstraintRows and Eigen's sparse product).
  std::vector<long> start(static_cast<size_t>(dim) + 1, 0);
  ForEachSvecEntry(p, [&start](int, long idx, double) { ++start[static_cast<size_t>(idx) + 1]; });
  for (long k = 0; k < dim; ++k) start[static_cast<size_t>(k) + 1] += start[static_cast<size_t>(k)];
  std::vector<long> next(start.begin(), start.end() - 1);
  std::vector<std::pair<int, double>> bucketed(static_cast<size_t>(start.back()));
  ForEachSvecEntry(p, [&](int i, long idx, double v) {
    bucketed[static_cast<size_t>(next[static_cast<size_t>(idx)]++)] = {i, v};
  });
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (long k = 0; k < dim; ++k) {
    const long b = start[static_cast<size_t>(k)], e = start[static_cast<size_t>(k) + 1];
    for (long s = b; s < e; ++s) {
      const auto [i, vi] = bucketed[static_cast<size_t>(s)];
      for (long t = b; t < e; ++t) {
        const auto [j, vj] = bucketed[static_cast<size_t>(t)];
        G(i, j) += vi * vj;
      }
    }
  }
  return G;
}

}  // namespace certigeo::sdp::internal
