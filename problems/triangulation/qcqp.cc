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

// V' A V as upper-triangle triplets into block 0 of `out`; entries below 1e-14 relative dropped
// (they are round-off of exact cancellations in the reduced constraints).
void ReduceInto(const SymSparse& A, int dim, const SpMat* V, sdp::SparseBlockMatrix* out) {
  if (V == nullptr) {
    for (const auto& e : A.entries) out->Add(0, e.row, e.col, e.value);
    return;
  }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * A.entries.size());
  double amax = 0.0;
  for (const auto& e : A.entries) {
    t.emplace_back(e.row, e.col, e.value);
    if (e.row != e.col) t.emplace_back(e.col, e.row, e.value);
    amax = std::max(amax, std::abs(e.value));
  }
  SpMat S(dim, dim);
  S.setFromTriplets(t.begin(), t.end());
  const SpMat R = SpMat(V->transpose() * S * (*V));
  for (int k = 0; k < R.outerSize(); ++k) {
    for (SpMat::InnerIterator it(R, k); it; ++it) {
      if (it.row() <= it.col() && std::abs(it.value()) > 1e-14 * amax) {
        out->Add(0, static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
      }
    }
  }
}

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

sdp::ConicProblem ToConic(const Qcqp& q) {
  const SpMat* V = q.V.cols() > 0 ? &q.V : nullptr;
  std::vector<sdp::Cone> cones = {{sdp::ConeKind::PSD, q.reduced_dim()}};
  const int ng = static_cast<int>(q.geq.size());
  if (ng > 0) cones.push_back({sdp::ConeKind::Nonnegative, ng});
  sdp::SparseBlockMatrix C;
  ReduceInto(q.cost, q.dim, V, &C);
  std::vector<sdp::SparseBlockMatrix> A;
  std::vector<double> b;
  for (size_t k = 0; k < q.eq.size(); ++k) {
    sdp::SparseBlockMatrix Ak;
    ReduceInto(q.eq[k], q.dim, V, &Ak);
    Ak.Normalize();
    if (Ak.NumEntries() == 0) continue;  // implied by the reduction
    A.push_back(std::move(Ak));
    b.push_back(q.eq_rhs[k]);
  }
  for (int j = 0; j < ng; ++j) {
    sdp::SparseBlockMatrix Bj;
    ReduceInto(q.geq[j], q.dim, V, &Bj);
    Bj.Add(1, j, j, -1.0);  // <B_j, W> - s_j = r_j, s_j >= 0
    A.push_back(std::move(Bj));
    b.push_back(q.geq_rhs[j]);
  }
  if (V != nullptr) {  // only the reduced fractional relaxations have dependent rows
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
