#include "sdp/compiled_problem.h"

#include <algorithm>
#include <cmath>

namespace certigeo::sdp::internal {

namespace {

double FroNorm(const std::vector<Entry>& upper, bool psd) {
  double s = 0.0;
  for (const auto& e : upper) s += (psd && e.row != e.col ? 2.0 : 1.0) * e.value * e.value;
  return std::sqrt(s);
}

void Expand(BlockCoef* coef) {
  coef->full.clear();
  for (const auto& e : coef->upper) {
    coef->full.push_back(e);
    if (e.row != e.col) coef->full.push_back({e.col, e.row, e.value});
  }
  std::vector<int> cols;
  for (const auto& e : coef->full) cols.push_back(e.col);
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  coef->cols = std::move(cols);
  coef->col_slot.clear();
  for (const auto& e : coef->full) {
    const auto it = std::lower_bound(coef->cols.begin(), coef->cols.end(), e.col);
    coef->col_slot.push_back(static_cast<int>(it - coef->cols.begin()));
  }
}

// Chooses, per PSD block, which variables get the dense Schur path.  The entrywise formula costs
// nnz_i * nnz_j per pair; the dense one costs ~2 n^2 |cols_j| once plus nnz_i per pair.
void ChooseSchurPaths(CompiledBlock* block) {
  const double n = block->cone.dim;
  double total_nnz = 0.0;
  for (const auto& coef : block->coefs) total_nnz += static_cast<double>(coef.full.size());
  for (auto& coef : block->coefs) {
    const double nnz = static_cast<double>(coef.full.size());
    const double entrywise = nnz * total_nnz;
    const double dense = 2.0 * n * n * static_cast<double>(coef.cols.size()) + total_nnz;
    coef.dense_schur = dense < entrywise;
  }
}

}  // namespace

CompiledProblem Compile(const ConicProblem& problem) {
  CompiledProblem cp;
  cp.m = problem.num_vars();
  cp.c = problem.c;
  cp.c_norm = problem.c.norm();
  cp.blocks.resize(problem.cones.size());
  for (size_t k = 0; k < problem.cones.size(); ++k) {
    const Cone& cone = problem.cones[k];
    cp.blocks[k].cone = cone;
    switch (cone.kind) {
      case ConeKind::PSD: cp.degree += cone.dim; break;
      case ConeKind::Nonnegative: cp.degree += cone.dim; break;
      case ConeKind::SecondOrder: cp.degree += 1; break;
      case ConeKind::Zero: cp.num_zero_rows += cone.dim; break;
    }
  }
  for (const auto& part : problem.A0.parts) {
    auto& block = cp.blocks[part.block];
    block.a0 = part.entries;
    block.a0_norm = FroNorm(part.entries, block.cone.kind == ConeKind::PSD);
  }
  double a0_sq = 0.0;
  for (const auto& block : cp.blocks) a0_sq += block.a0_norm * block.a0_norm;
  cp.a0_norm = std::sqrt(a0_sq);

  std::vector<size_t> coef_count(cp.blocks.size(), 0);
  for (const auto& a : problem.A) {
    for (const auto& part : a.parts) ++coef_count[part.block];
  }
  for (size_t k = 0; k < cp.blocks.size(); ++k) cp.blocks[k].coefs.reserve(coef_count[k]);
  for (int i = 0; i < cp.m; ++i) {
    for (const auto& part : problem.A[i].parts) {
      auto& block = cp.blocks[part.block];
      BlockCoef coef;
      coef.var = i;
      coef.upper = part.entries;
      coef.norm_fro = FroNorm(part.entries, block.cone.kind == ConeKind::PSD);
      if (block.cone.kind == ConeKind::PSD) Expand(&coef);
      block.coefs.push_back(std::move(coef));
    }
  }
  for (auto& block : cp.blocks) {
    const bool psd = block.cone.kind == ConeKind::PSD;
    const int n = block.cone.dim;
    auto flatten = [&](const std::vector<Entry>& upper, int var, std::vector<FlatEntry>* out) {
      for (const auto& e : upper) {
        out->push_back({var, psd ? e.row + e.col * n : e.row, e.value});
        if (psd && e.row != e.col) out->push_back({var, e.col + e.row * n, e.value});
      }
    };
    size_t total = 0;
    for (const auto& coef : block.coefs) total += (psd ? 2 : 1) * coef.upper.size();
    block.flat.reserve(total);
    for (const auto& coef : block.coefs) flatten(coef.upper, coef.var, &block.flat);
    flatten(block.a0, 0, &block.flat_a0);
    if (psd) {
      ChooseSchurPaths(&block);
    } else {
      block.dense_coefs = Eigen::MatrixXd::Zero(block.cone.dim, block.coefs.size());
      for (size_t j = 0; j < block.coefs.size(); ++j) {
        for (const auto& e : block.coefs[j].upper) block.dense_coefs(e.row, j) = e.value;
      }
      const size_t nc = block.coefs.size();
      block.schur_offset.clear();
      // Zero blocks enter the Schur system through Bz, not through these offsets.
      for (size_t q = 0; q < nc && block.cone.kind != ConeKind::Zero; ++q) {
        for (size_t p = 0; p <= q; ++p) {
          const long a = std::min(block.coefs[p].var, block.coefs[q].var);
          const long b = std::max(block.coefs[p].var, block.coefs[q].var);
          block.schur_offset.push_back(a + b * static_cast<long>(cp.m));
        }
      }
      if (block.cone.kind == ConeKind::SecondOrder) {
        Eigen::MatrixXd jb = block.dense_coefs;
        jb.bottomRows(jb.rows() - 1) *= -1.0;
        block.soc_bjb = block.dense_coefs.transpose() * jb;
      }
    }
  }
  return cp;
}

void ApplyAdjoint(const CompiledProblem& cp, const Eigen::VectorXd& y, BlockMatrix* out,
                  bool subtract_a0) {
  const double* yd = y.data();
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    Eigen::MatrixXd& B = out->blocks[k];
    B.setZero();
    double* bd = B.data();
    if (subtract_a0) {
      for (const auto& e : block.flat_a0) bd[e.offset] -= e.value;
    }
    for (const auto& e : block.flat) bd[e.offset] += e.value * yd[e.var];
  }
}

void ApplyForward(const CompiledProblem& cp, const BlockMatrix& D, Eigen::VectorXd* out) {
  out->setZero(cp.m);
  double* od = out->data();
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const double* bd = D.blocks[k].data();
    for (const auto& e : cp.blocks[k].flat) od[e.var] += e.value * bd[e.offset];
  }
}

}  // namespace certigeo::sdp::internal
