#include "sdp/svec.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace certigeo::sdp::internal {

namespace {

long SvecSize(const Cone& cone) {
  const long n = cone.dim;
  return cone.kind == ConeKind::PSD ? n * (n + 1) / 2 : n;
}

}  // namespace

long SvecDimension(const std::vector<Cone>& cones) {
  long dim = 0;
  for (const auto& cone : cones) dim += SvecSize(cone);
  return dim;
}

Eigen::SparseMatrix<double> SvecConstraintRows(const ConicProblem& p) {
  std::vector<long> offset(p.cones.size() + 1, 0);
  for (size_t k = 0; k < p.cones.size(); ++k) offset[k + 1] = offset[k] + SvecSize(p.cones[k]);
  std::vector<Eigen::Triplet<double>> trip;
  for (int i = 0; i < p.num_vars(); ++i) {
    for (const auto& part : p.A[i].parts) {
      const bool psd = p.cones[part.block].kind == ConeKind::PSD;
      for (const auto& e : part.entries) {
        const int lo = std::min(e.row, e.col), hi = std::max(e.row, e.col);
        const long idx = psd ? offset[part.block] + static_cast<long>(hi) * (hi + 1) / 2 + lo
                             : offset[part.block] + e.row;
        trip.emplace_back(i, idx, psd && lo != hi ? std::sqrt(2.0) * e.value : e.value);
      }
    }
  }
  Eigen::SparseMatrix<double> S(p.num_vars(), offset.back());
  S.setFromTriplets(trip.begin(), trip.end());
  return S;
}

}  // namespace certigeo::sdp::internal
