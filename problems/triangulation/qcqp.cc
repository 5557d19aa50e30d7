#include "problems/triangulation/qcqp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseQR>

#include "sdp/builders.h"

namespace certigeo::triangulation::internal {

void SymSparse::AddBilinear(int a, int b, double alpha) {
  if (a == b) {
    entries.push_back({a, a, alpha});
  } else {
    entries.push_back({std::min(a, b), std::max(a, b), 0.5 * alpha});
  }
}

double SymSparse::Quadratic(const Eigen::VectorXd& z) const {
  double s = 0.0;
  for (const auto& e : entries) {
    s += (e.row == e.col ? 1.0 : 2.0) * e.value * z(e.row) * z(e.col);
  }
  return s;
}

Eigen::VectorXd SymSparse::Apply(const Eigen::VectorXd& z) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(z.size());
  for (const auto& e : entries) {
    out(e.row) += e.value * z(e.col);
    if (e.row != e.col) out(e.col) += e.value * z(e.row);
  }
  return out;
}

Eigen::MatrixXd SymSparse::Dense(int dim) const {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(dim, dim);
  for (const auto& e : entries) {
    D(e.row, e.col) += e.value;
    if (e.row != e.col) D(e.col, e.row) += e.value;
  }
  return D;
}

double SymSparse::Inner(const Eigen::MatrixXd& Z) const {
  double s = 0.0;
  for (const auto& e : entries) s += (e.row == e.col ? 1.0 : 2.0) * e.value * Z(e.row, e.col);
  return s;
}

void SymSparse::Merge() {
  std::sort(entries.begin(), entries.end(), [](const sdp::Entry& a, const sdp::Entry& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  std::vector<sdp::Entry> out;
  for (const auto& e : entries) {
    if (!out.empty() && out.back().row == e.row && out.back().col == e.col) {
      out.back().value += e.value;
    } else {
      out.push_back(e);
    }
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const sdp::Entry& e) { return e.value == 0.0; }),
            out.end());
  entries = std::move(out);
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// V' A V as upper-triangle entries into block 0 of `out`; entries below 1e-14 relative dropped
// (they are round-off of exact cancellations in the reduced constraints).  Thousands of
// constraints are reduced per solve, each with a handful of entries, and every row of V has at
// most 7 nonzeros: accumulating the row outer products in a dense scratch is far cheaper than a
// sparse matrix product (with its allocations) per constraint.
class Reducer {
 public:
  explicit Reducer(const SpMat* V) : V_(V) {
    if (V == nullptr) return;
    rows_ = Eigen::SparseMatrix<double, Eigen::RowMajor>(*V);
    rows_.makeCompressed();
    const Eigen::Index r = V->cols();
    acc_ = Eigen::MatrixXd::Zero(r, r);
    mark_.assign(static_cast<size_t>(r * r), 0);
  }

  void Into(const SymSparse& A, sdp::SparseBlockMatrix* out) {
    if (V_ == nullptr) {
      for (const auto& e : A.entries) out->Add(0, e.row, e.col, e.value);
      return;
    }
    double amax = 0.0;
    for (const auto& e : A.entries) {
      amax = std::max(amax, std::abs(e.value));
      for (RowIt ia(rows_, e.row); ia; ++ia) {
        for (RowIt ib(rows_, e.col); ib; ++ib) {
          const double v = e.value * ia.value() * ib.value();
          Add(static_cast<int>(ia.col()), static_cast<int>(ib.col()), v);
          if (e.row != e.col) Add(static_cast<int>(ib.col()), static_cast<int>(ia.col()), v);
        }
      }
    }
    const Eigen::Index r = acc_.rows();
    std::sort(touched_.begin(), touched_.end());
    for (const Eigen::Index k : touched_) {
      const int row = static_cast<int>(k % r), col = static_cast<int>(k / r);
      const double v = acc_(row, col);
      if (std::abs(v) > 1e-14 * amax) out->Add(0, row, col, v);
      acc_(row, col) = 0.0;
      mark_[static_cast<size_t>(k)] = 0;
    }
    touched_.clear();
  }

 private:
  using RowIt = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;

  // Full-matrix contribution at (i, j), kept in the upper triangle.
  void Add(int i, int j, double v) {
    if (i > j) return;  // its mirror (j, i) carries the same value into (i, j) of the upper part
    const Eigen::Index k = i + j * acc_.rows();
    if (!mark_[static_cast<size_t>(k)]) {
      mark_[static_cast<size_t>(k)] = 1;
      touched_.push_back(k);
    }
    acc_(i, j) += v;
  }

  const SpMat* V_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> rows_;
  Eigen::MatrixXd acc_;
  std::vector<char> mark_;
  std::vector<Eigen::Index> touched_;
};

// Indices of a maximal linearly independent subset of the constraints (sparse rank-revealing
// QR of the svec'd constraint matrices): the reduction and BSym leave dependent rows, and a
// dependent row makes the solver's Schur complement singular.
std::vector<int> IndependentRows(const std::vector<sdp::SparseBlockMatrix>& A, int d) {
  std::vector<Eigen::Triplet<double>> t;
  const int m = static_cast<int>(A.size());
  const long svec = static_cast<long>(d) * (d + 1) / 2;
  for (int k = 0; k < m; ++k) {
    double norm2 = 0.0;
    for (const auto& part : A[k].parts) {
      for (const auto& e : part.entries) norm2 += (e.row == e.col ? 1.0 : 2.0) * e.value * e.value;
    }
    const double inv = 1.0 / std::sqrt(norm2);
    for (const auto& part : A[k].parts) {
      for (const auto& e : part.entries) {
        long row = 0;
        if (part.block == 0) {
          row = static_cast<long>(e.col) * (e.col + 1) / 2 + e.row;  // upper triangle, column-wise
        } else {
          row = svec + e.row;
        }
        t.emplace_back(row, k, (e.row == e.col ? 1.0 : std::sqrt(2.0)) * e.value * inv);
      }
    }
  }
  long rows = svec;
  for (const auto& a : A) {
    for (const auto& part : a.parts) {
      for (const auto& e : part.entries) {
        if (part.block != 0) rows = std::max(rows, svec + e.row + 1);
      }
    }
  }
  SpMat M(rows, m);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  Eigen::SparseQR<SpMat, Eigen::COLAMDOrdering<int>> qr;
  qr.setPivotThreshold(1e-9);
  qr.compute(M);
  std::vector<int> keep;
  if (qr.info() != Eigen::Success) {
    for (int k = 0; k < m; ++k) keep.push_back(k);
    return keep;
  }
  const auto& perm = qr.colsPermutation();
  for (int k = 0; k < static_cast<int>(qr.rank()); ++k) keep.push_back(perm.indices()(k));
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace

sdp::ConicProblem ToConic(const Qcqp& q, bool drop_dependent_rows, bool with_cheirality) {
  const SpMat* V = q.V.cols() > 0 ? &q.V : nullptr;
  std::vector<sdp::Cone> cones = {{sdp::ConeKind::PSD, q.reduced_dim()}};
  const int ng = static_cast<int>(q.geq.size()) - (with_cheirality ? 0 : q.num_cheirality);
  if (ng > 0) cones.push_back({sdp::ConeKind::Nonnegative, ng});
  Reducer reduce(V);
  sdp::SparseBlockMatrix C;
  reduce.Into(q.cost, &C);
  std::vector<sdp::SparseBlockMatrix> A;
  std::vector<double> b;
  for (size_t k = 0; k < q.eq.size(); ++k) {
    sdp::SparseBlockMatrix Ak;
    reduce.Into(q.eq[k], &Ak);
    Ak.Normalize();
    if (Ak.NumEntries() == 0) continue;  // implied by the reduction
    A.push_back(std::move(Ak));
    b.push_back(q.eq_rhs[k]);
  }
  for (int j = 0; j < ng; ++j) {
    sdp::SparseBlockMatrix Bj;
    reduce.Into(q.geq[j], &Bj);
    Bj.Add(1, j, j, -1.0);  // <B_j, W> - s_j = r_j, s_j >= 0
    A.push_back(std::move(Bj));
    b.push_back(q.geq_rhs[j]);
  }
  if (V != nullptr && drop_dependent_rows) {  // only the reduced fractional ones have them
    const std::vector<int> keep = IndependentRows(A, q.reduced_dim());
    std::vector<sdp::SparseBlockMatrix> A2;
    std::vector<double> b2;
    for (int k : keep) {
      A2.push_back(std::move(A[k]));
      b2.push_back(b[k]);
    }
    A = std::move(A2);
    b = std::move(b2);
  }
  return sdp::FromStandardForm(cones, C, A, Eigen::Map<const Eigen::VectorXd>(b.data(), b.size()));
}

Eigen::MatrixXd LiftedMatrix(const Qcqp& q, const Eigen::MatrixXd& W) {
  if (q.V.cols() == 0) return W;
  const Eigen::MatrixXd Vd = Eigen::MatrixXd(q.V);
  return Vd * W * Vd.transpose();
}

}  // namespace certigeo::triangulation::internal
