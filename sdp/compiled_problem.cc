#include "sdp/compiled_problem.h"

#include <algorithm>
#include <cmath>

#include "sdp/dense_la.h"

namespace certigeo::sdp::internal {

namespace {

double FroNorm(const std::vector<Entry>& upper, bool psd) {
  double s = 0.0;
  for (const auto& e : upper) s += (psd && e.row != e.col ? 2.0 : 1.0) * e.value * e.value;
  return std::sqrt(s);
}

// `full` (both triangles), the distinct columns and each entry's slot among them.  Linear in
// nnz + n: a dense coefficient of a block of order 22 has ~500 entries, and sorting and
// searching them was most of Setup() on such problems.
void Expand(BlockCoef* coef, int n, std::vector<int>* slot_of_col) {
  coef->full.clear();
  coef->full.reserve(2 * coef->upper.size());
  for (const auto& e : coef->upper) {
    coef->full.push_back(e);
    if (e.row != e.col) coef->full.push_back({e.col, e.row, e.value});
  }
  std::vector<int>& slot = *slot_of_col;
  slot.assign(static_cast<size_t>(n), -1);
  for (const auto& e : coef->full) slot[static_cast<size_t>(e.col)] = 0;
  coef->cols.clear();
  for (int c = 0; c < n; ++c) {
    if (slot[static_cast<size_t>(c)] < 0) continue;
    slot[static_cast<size_t>(c)] = static_cast<int>(coef->cols.size());
    coef->cols.push_back(c);
  }
  coef->col_slot.clear();
  coef->col_slot.reserve(coef->full.size());
  for (const auto& e : coef->full) coef->col_slot.push_back(slot[static_cast<size_t>(e.col)]);
}

// The factored Schur path (AddPsdSchurFactored) pays for dense products, so it is only taken
// from this order on; below it the blocks keep the per-entry formulas, whose round-off the
// ill-posed SDPLIB hinf solves (blocks of order <= 18) were tuned on.
constexpr int kFactoredSchurMinDim = 20;
// What a flop of the per-entry loops (scattered loads, short dots) costs in dgemm / dsyrk
// flops.  Set so that the choice follows the measured crossover: on random SDPs with a 22x22
// block and 43 constraints the factored path breaks even at ~20 random entries per
// coefficient and wins from ~50 (1.4x) to dense (6x); on SDPLIB control2 it wins (15 against
// 18-30 ms), on control4 and control5 it loses by ~20% and is not taken.
constexpr double kBlas3Advantage = 8.0;
// No more than this many doubles for the stacked coefficients of one block (32 MB).
constexpr double kMaxStackedCoefs = 4.0 * 1024 * 1024;

// Chooses, per PSD block, which variables get the dense Schur path.  The entrywise formula costs
// nnz_i * nnz_j per pair; the dense one costs ~2 n^2 |cols_j| once (a dgemm) plus nnz_j n to
// form X A_j and nnz_i per pair.  Then whether the whole block takes the factored path
// instead: 2 n^3 per coef for each of its two products and n^2 per pair for the rank-k update,
// all at BLAS-3 speed.
void ChooseSchurPaths(CompiledBlock* block) {
  const double n = block->cone.dim;
  double total_nnz = 0.0;
  for (const auto& coef : block->coefs) total_nnz += static_cast<double>(coef.full.size());
  // In units of a dgemm flop: the per-entry paths' loops count kBlas3Advantage each.
  double per_entry = 0.0;
  for (auto& coef : block->coefs) {
    const double nnz = static_cast<double>(coef.full.size());
    const double entrywise = nnz * total_nnz;
    const double dense = 2.0 * n * n * static_cast<double>(coef.cols.size()) + total_nnz;
    coef.dense_schur = dense < entrywise;
    per_entry += coef.dense_schur
                     ? 2.0 * n * n * static_cast<double>(coef.cols.size()) +
                           kBlas3Advantage * (nnz * n + total_nnz)
                     : kBlas3Advantage * entrywise;
  }
  const double nc = static_cast<double>(block->coefs.size());
  const double factored = 4.0 * n * n * n * nc + n * n * nc * nc;
  block->factored_schur = block->cone.dim >= kFactoredSchurMinDim && nc > 0 &&
                          n * n * nc <= kMaxStackedCoefs && factored < per_entry;
  block->schur_flops = block->factored_schur ? factored : per_entry;
  if (!block->factored_schur) return;
  const int ni = block->cone.dim;
  const Eigen::Index rows = ni * static_cast<Eigen::Index>(nc);  // leading dimension
  block->stacked_coefs = Eigen::MatrixXd::Zero(rows, ni);
  block->coef_vars_leading = true;
  for (size_t q = 0; q < block->coefs.size(); ++q) {
    const BlockCoef& coef = block->coefs[q];
    block->coef_vars_leading = block->coef_vars_leading && coef.var == static_cast<int>(q);
    double* a = block->stacked_coefs.data() + static_cast<Eigen::Index>(q) * ni;
    for (const auto& e : coef.full) a[e.row + e.col * rows] += e.value;
  }
  if (!block->coef_vars_leading) return;
  const Eigen::Index packed = static_cast<Eigen::Index>(ni) * (ni + 1) / 2;
  block->packed_coefs = Eigen::MatrixXd::Zero(packed, static_cast<Eigen::Index>(nc));
  block->packed_scratch = Eigen::VectorXd::Zero(packed);
  for (Eigen::Index q = 0; q < static_cast<Eigen::Index>(nc); ++q) {
    const double* a = block->stacked_coefs.data() + q * ni;
    double* out = block->packed_coefs.col(q).data();
    for (int j = 0; j < ni; ++j) {
      for (int i = 0; i <= j; ++i) *out++ = a[i + j * rows];
    }
  }
}

// Nonnegative blocks: B' diag(h) B by rows (sum of nnz_r^2 multiply-adds) when that is under a
// quarter of the dense product's dim nc^2 (which runs at several times the speed per flop).
// From the coefficients' entries (row = entry row, one per row and coef after Normalize), in
// coef order, so each row lists its coefs by increasing index.
void ChooseDiagonalSchurPath(CompiledBlock* block) {
  const size_t dim = static_cast<size_t>(block->cone.dim);
  std::vector<int> start(dim + 1, 0);
  for (const auto& coef : block->coefs) {
    for (const auto& e : coef.upper) ++start[static_cast<size_t>(e.row) + 1];
  }
  double sparse_cost = 0.0;
  for (size_t r = 0; r < dim; ++r) {
    sparse_cost += static_cast<double>(start[r + 1]) * start[r + 1];
    start[r + 1] += start[r];
  }
  const double nc = static_cast<double>(block->coefs.size());
  block->diag_row_start.clear();
  block->diag_row_entries.clear();
  if (!(4.0 * sparse_cost < static_cast<double>(dim) * nc * nc)) return;
  block->diag_row_entries.resize(static_cast<size_t>(start[dim]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t j = 0; j < block->coefs.size(); ++j) {
    for (const auto& e : block->coefs[j].upper) {
      block->diag_row_entries[static_cast<size_t>(fill[static_cast<size_t>(e.row)]++)] = {
          static_cast<int>(j), e.value};
    }
  }
  block->diag_row_start = std::move(start);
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
  std::vector<int> slot_of_col;
  for (int i = 0; i < cp.m; ++i) {
    for (const auto& part : problem.A[i].parts) {
      auto& block = cp.blocks[part.block];
      BlockCoef coef;
      coef.var = i;
      coef.upper = part.entries;
      coef.norm_fro = FroNorm(part.entries, block.cone.kind == ConeKind::PSD);
      if (block.cone.kind == ConeKind::PSD) Expand(&coef, block.cone.dim, &slot_of_col);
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
    block.flat_a0.reserve((psd ? 2 : 1) * block.a0.size());
    flatten(block.a0, 0, &block.flat_a0);
    if (psd) {
      ChooseSchurPaths(&block);
    } else {
      block.dense_coefs = Eigen::MatrixXd::Zero(block.cone.dim, block.coefs.size());
      for (size_t j = 0; j < block.coefs.size(); ++j) {
        for (const auto& e : block.coefs[j].upper) block.dense_coefs(e.row, j) = e.value;
      }
      const size_t nc = block.coefs.size();
      if (block.cone.kind == ConeKind::Nonnegative) ChooseDiagonalSchurPath(&block);
      block.schur_offset.clear();
      if (block.cone.kind != ConeKind::Zero) block.schur_offset.reserve(nc * (nc + 1) / 2);
      // Zero blocks enter the Schur system through Bz, not through these offsets.
      for (size_t q = 0; q < nc && block.cone.kind != ConeKind::Zero; ++q) {
        for (size_t p = 0; p <= q; ++p) {
          const long a = std::min(block.coefs[p].var, block.coefs[q].var);
          const long b = std::max(block.coefs[p].var, block.coefs[q].var);
          block.schur_offset.push_back(a + b * static_cast<long>(cp.m));
        }
      }
      if (block.cone.kind == ConeKind::SecondOrder) {
        // B'JB = b0 b0' - B_rest' B_rest (b0' the first row of B, B_rest the others): no copy of B.
        const Eigen::Index nr = block.dense_coefs.rows();
        // Lazy products: these are tiny (dim x nc), where Eigen's blocked gemm spends its time
        // packing (2% of a one-shot orbsoc40 solve).
        block.soc_bjb = block.dense_coefs.row(0).transpose() * block.dense_coefs.row(0);
        block.soc_bjb.noalias() -= block.dense_coefs.bottomRows(nr - 1).transpose().lazyProduct(
            block.dense_coefs.bottomRows(nr - 1));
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
    double* bd = B.data();
    if (block.factored_schur && block.coef_vars_leading) {
      // Dense coefficients: packed(B) = [packed A_1 .. packed A_nc] y, one dgemv; then unpacked.
      const int n = block.cone.dim;
      double* pk = block.packed_scratch.data();
      Gemv(false, static_cast<int>(block.packed_coefs.rows()), static_cast<int>(block.coefs.size()),
           1.0, block.packed_coefs.data(), static_cast<int>(block.packed_coefs.rows()), yd, 0.0, pk);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i <= j; ++i) {
          const double v = *pk++;
          bd[i + j * n] = v;
          bd[j + i * n] = v;
        }
      }
      if (subtract_a0) {
        for (const auto& e : block.flat_a0) bd[e.offset] -= e.value;
      }
      continue;
    }
    B.setZero();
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
    const auto& block = cp.blocks[k];
    const double* bd = D.blocks[k].data();
    if (block.factored_schur && block.coef_vars_leading) {
      // <A_q, D> = sum over i <= j of w_ij A_q(i, j) D(i, j), w = 2 off the diagonal (A_q is
      // symmetric; D is symmetrized, as the entrywise sum over both triangles does).
      const int n = block.cone.dim;
      double* pk = block.packed_scratch.data();
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < j; ++i) *pk++ = bd[i + j * n] + bd[j + i * n];
        *pk++ = bd[j + j * n];
      }
      Gemv(true, static_cast<int>(block.packed_coefs.rows()), static_cast<int>(block.coefs.size()),
           1.0, block.packed_coefs.data(), static_cast<int>(block.packed_coefs.rows()),
           block.packed_scratch.data(), 1.0, od);
      continue;
    }
    for (const auto& e : block.flat) od[e.var] += e.value * bd[e.offset];
  }
}

}  // namespace certigeo::sdp::internal
