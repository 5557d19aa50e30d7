// certigeo::sdp — conic problem data.
//
// One problem class serves every caller: a linear objective over a product of cones
// (zero, nonnegative orthant, second-order, dense PSD blocks).  The convention is SDPA's:
//
//   (P)  minimize    c' y
//        subject to  Z = sum_i y_i A_i - A_0  in K          ("LMI form", y free)
//   (D)  maximize    <A_0, X>
//        subject to  <A_i, X> = c_i  (i = 1..m),  X in K*  ("standard form")
//
// K is the product of the cones in `cones`; every cone here is self-dual except the zero cone,
// whose dual is the free cone: a Zero block makes `sum_i y_i A_i - A_0 = 0` an equality on y,
// and the matching part of X is free.  Weak duality: c'y - <A_0, X> = <Z, X> >= 0.
//
// SDPLIB's published optima are the common value of (P) and (D).  The builders in builders.h
// map the other common forms (min <C,X> s.t. A(X) = b; min c'y s.t. F0 + sum y_i F_i >= 0)
// onto this one.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace certigeo::sdp {

enum class ConeKind {
  Zero,          ///< {0}^n: equality constraints on y; X part is free.
  Nonnegative,   ///< R^n_+ (SDPA "diagonal" / LP block).
  SecondOrder,   ///< {(x0, x1) : x0 >= ||x1||}, dimension n >= 1.
  PSD,           ///< n x n symmetric positive semidefinite matrices.
};

const char* ToString(ConeKind kind);

/// One factor of the cone product.  `dim` is the vector length, or the matrix order for PSD.
struct Cone {
  ConeKind kind = ConeKind::PSD;
  int dim = 0;
};

/// One stored coefficient of a symmetric block.  For PSD blocks (row, col) is one triangle
/// entry and stands for both (row, col) and (col, row); row <= col after Normalize().
/// For vector cones row == col is the vector index.
struct Entry {
  int row = 0;
  int col = 0;
  double value = 0.0;
};

/// The part of a symmetric block-diagonal matrix that falls in one block.
struct BlockEntries {
  int block = 0;
  std::vector<Entry> entries;
};

/// A sparse symmetric block-diagonal matrix: only blocks with nonzeros are listed.
struct SparseBlockMatrix {
  std::vector<BlockEntries> parts;

  /// Adds `value` at (row, col) of `block` (either triangle; duplicates are summed on Normalize).
  void Add(int block, int row, int col, double value);
  /// Add() for builders that write the blocks in increasing order (each block's entries before
  /// the next block's): only the last part is looked at, where Add() searches every part for
  /// `block`, which is quadratic over a build with a block per point.  Meant for a `block` that
  /// no part but the last has; otherwise it starts a second part for it, which Normalize()
  /// merges, so the matrix is the same either way.
  void AddInOrder(int block, int row, int col, double value);
  /// Sorts parts by block and entries by (row, col), upper triangle, sums duplicates, drops zeros.
  void Normalize();
  /// True when Normalize() would change nothing (checked in one pass, no allocation).
  bool IsNormalized() const;
  /// Number of stored entries over all blocks.
  int NumEntries() const;
};

/// A conic program in the SDPA convention described at the top of this file.
struct ConicProblem {
  std::vector<Cone> cones;
  Eigen::VectorXd c;                        ///< objective of (P), length m
  SparseBlockMatrix A0;                     ///< constant matrix A_0 (SDPA's F_0)
  std::vector<SparseBlockMatrix> A;         ///< A[i] multiplies y_i, i = 0..m-1 (SDPA's F_{i+1})

  int num_vars() const { return static_cast<int>(A.size()); }
  int num_blocks() const { return static_cast<int>(cones.size()); }

  /// Checks sizes, indices and finiteness; on failure returns false and explains in *why.
  bool Validate(std::string* why) const;
  /// Normalizes every sparse matrix (see SparseBlockMatrix::Normalize).
  void Normalize();
  /// True when every sparse matrix is already normalized.
  bool IsNormalized() const;
};

/// Dense values of a block-diagonal quantity (X or Z).  Block k is an n x n matrix for PSD
/// cones and an n x 1 column for vector cones (Zero, Nonnegative, SecondOrder).
struct BlockMatrix {
  std::vector<Eigen::MatrixXd> blocks;

  /// Zero-filled storage shaped for `cones`.
  static BlockMatrix Zeros(const std::vector<Cone>& cones);
};

/// <S, D> for a sparse and a dense block matrix of the same shape (full symmetric inner product).
double Inner(const std::vector<Cone>& cones, const SparseBlockMatrix& S, const BlockMatrix& D);
/// Adds alpha * S into D (both triangles of PSD blocks).
void AddTo(const std::vector<Cone>& cones, const SparseBlockMatrix& S, double alpha, BlockMatrix* D);
/// The LMI slack Z(y) = sum_i y_i A_i - A0 (A0 added first, then the A_i in order).
BlockMatrix LmiSlack(const ConicProblem& problem, const Eigen::VectorXd& y);

}  // namespace certigeo::sdp
