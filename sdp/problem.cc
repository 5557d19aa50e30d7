#include "sdp/problem.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace certigeo::sdp {

const char* ToString(ConeKind kind) {
  switch (kind) {
    case ConeKind::Zero: return "zero";
    case ConeKind::Nonnegative: return "nonnegative";
    case ConeKind::SecondOrder: return "second_order";
    case ConeKind::PSD: return "psd";
  }
  return "?";
}

void SparseBlockMatrix::Add(int block, int row, int col, double value) {
  // Builders add block by block: the last part is the usual hit.
  if (!parts.empty() && parts.back().block == block) {
    parts.back().entries.push_back({row, col, value});
    return;
  }
  for (auto& p : parts) {
    if (p.block == block) {
      p.entries.push_back({row, col, value});
      return;
    }
  }
  parts.push_back({block, {{row, col, value}}});
}

void SparseBlockMatrix::AddInOrder(int block, int row, int col, double value) {
  if (parts.empty() || parts.back().block != block) parts.push_back({block, {}});
  parts.back().entries.push_back({row, col, value});
}

void SparseBlockMatrix::Normalize() {
  std::sort(parts.begin(), parts.end(),
            [](const BlockEntries& a, const BlockEntries& b) { return a.block < b.block; });
  // Merge parts that name the same block.
  std::vector<BlockEntries> merged;
  for (auto& p : parts) {
    if (!merged.empty() && merged.back().block == p.block) {
      merged.back().entries.insert(merged.back().entries.end(), p.entries.begin(), p.entries.end());
    } else {
      merged.push_back(std::move(p));
    }
  }
  for (auto& p : merged) {
    for (auto& e : p.entries) {
      if (e.row > e.col) std::swap(e.row, e.col);
    }
    std::sort(p.entries.begin(), p.entries.end(), [](const Entry& a, const Entry& b) {
      return a.row != b.row ? a.row < b.row : a.col < b.col;
    });
    std::vector<Entry> out;
    for (const auto& e : p.entries) {
      if (!out.empty() && out.back().row == e.row && out.back().col == e.col) {
        out.back().value += e.value;
      } else {
        out.push_back(e);
      }
    }
    out.erase(std::remove_if(out.begin(), out.end(), [](const Entry& e) { return e.value == 0.0; }),
              out.end());
    p.entries = std::move(out);
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [](const BlockEntries& p) { return p.entries.empty(); }),
               merged.end());
  parts = std::move(merged);
}

bool SparseBlockMatrix::IsNormalized() const {
  for (size_t k = 0; k < parts.size(); ++k) {
    const auto& p = parts[k];
    if (p.entries.empty() || (k > 0 && !(parts[k - 1].block < p.block))) return false;
    for (size_t t = 0; t < p.entries.size(); ++t) {
      const Entry& e = p.entries[t];
      if (e.row > e.col || e.value == 0.0) return false;
      if (t > 0) {
        const Entry& d = p.entries[t - 1];
        if (!(d.row < e.row || (d.row == e.row && d.col < e.col))) return false;
      }
    }
  }
  return true;
}

int SparseBlockMatrix::NumEntries() const {
  int n = 0;
  for (const auto& p : parts) n += static_cast<int>(p.entries.size());
  return n;
}

namespace {

bool CheckMatrix(const std::vector<Cone>& cones, const SparseBlockMatrix& S, const std::string& name,
                 std::string* why) {
  for (const auto& p : S.parts) {
    if (p.block < 0 || p.block >= static_cast<int>(cones.size())) {
      *why = name + ": block index " + std::to_string(p.block + 1) + " out of range";
      return false;
    }
    const Cone& cone = cones[p.block];
    for (const auto& e : p.entries) {
      if (!std::isfinite(e.value)) {
        *why = name + ": non-finite value in block " + std::to_string(p.block + 1);
        return false;
      }
      if (e.row < 0 || e.col < 0 || e.row >= cone.dim || e.col >= cone.dim) {
        std::ostringstream os;
        os << name << ": entry (" << e.row + 1 << "," << e.col + 1 << ") outside block "
           << p.block + 1 << " of size " << cone.dim;
        *why = os.str();
        return false;
      }
      if (cone.kind != ConeKind::PSD && e.row != e.col) {
        std::ostringstream os;
        os << name << ": off-diagonal entry (" << e.row + 1 << "," << e.col + 1 << ") in "
           << ToString(cone.kind) << " block " << p.block + 1;
        *why = os.str();
        return false;
      }
    }
  }
  return true;
}

}  // namespace

bool ConicProblem::Validate(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  if (cones.empty()) {
    *why = "problem has no cone blocks";
    return false;
  }
  for (size_t k = 0; k < cones.size(); ++k) {
    if (cones[k].dim <= 0) {
      *why = "block " + std::to_string(k + 1) + " has non-positive size";
      return false;
    }
  }
  if (c.size() != num_vars()) {
    *why = "objective has " + std::to_string(c.size()) + " entries for " +
           std::to_string(num_vars()) + " variables";
    return false;
  }
  if (!c.allFinite()) {
    *why = "objective vector has a non-finite entry";
    return false;
  }
  if (!CheckMatrix(cones, A0, "A0", why)) return false;
  for (int i = 0; i < num_vars(); ++i) {
    std::string name = "A";  // appended, not operator+: GCC 12 warns falsely (-Wrestrict)
    name += std::to_string(i + 1);
    if (!CheckMatrix(cones, A[i], name, why)) return false;
  }
  return true;
}

bool ConicProblem::IsNormalized() const {
  if (!A0.IsNormalized()) return false;
  for (const auto& a : A) {
    if (!a.IsNormalized()) return false;
  }
  return true;
}

void ConicProblem::Normalize() {
  A0.Normalize();
  for (auto& a : A) a.Normalize();
}

BlockMatrix BlockMatrix::Zeros(const std::vector<Cone>& cones) {
  BlockMatrix m;
  m.blocks.reserve(cones.size());
  for (const auto& cone : cones) {
    if (cone.kind == ConeKind::PSD) {
      m.blocks.push_back(Eigen::MatrixXd::Zero(cone.dim, cone.dim));
    } else {
      m.blocks.push_back(Eigen::MatrixXd::Zero(cone.dim, 1));
    }
  }
  return m;
}

double Inner(const std::vector<Cone>& cones, const SparseBlockMatrix& S, const BlockMatrix& D) {
  double sum = 0.0;
  for (const auto& p : S.parts) {
    const Eigen::MatrixXd& B = D.blocks[p.block];
    if (cones[p.block].kind == ConeKind::PSD) {
      for (const auto& e : p.entries) {
        sum += e.row == e.col ? e.value * B(e.row, e.row)
                              : e.value * (B(e.row, e.col) + B(e.col, e.row));
      }
    } else {
      for (const auto& e : p.entries) sum += e.value * B(e.row, 0);
    }
  }
  return sum;
}

void AddTo(const std::vector<Cone>& cones, const SparseBlockMatrix& S, double alpha,
           BlockMatrix* D) {
  for (const auto& p : S.parts) {
    Eigen::MatrixXd& B = D->blocks[p.block];
    if (cones[p.block].kind == ConeKind::PSD) {
      for (const auto& e : p.entries) {
        B(e.row, e.col) += alpha * e.value;
        if (e.row != e.col) B(e.col, e.row) += alpha * e.value;
      }
    } else {
      for (const auto& e : p.entries) B(e.row, 0) += alpha * e.value;
    }
  }
}

BlockMatrix LmiSlack(const ConicProblem& problem, const Eigen::VectorXd& y) {
  BlockMatrix Z = BlockMatrix::Zeros(problem.cones);
  AddTo(problem.cones, problem.A0, -1.0, &Z);
  for (int i = 0; i < problem.num_vars(); ++i) AddTo(problem.cones, problem.A[i], y[i], &Z);
  return Z;
}

}  // namespace certigeo::sdp
