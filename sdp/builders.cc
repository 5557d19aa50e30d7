#include "sdp/builders.h"

namespace certigeo::sdp {

namespace {

SparseBlockMatrix Scaled(const SparseBlockMatrix& S, double alpha) {
  SparseBlockMatrix out = S;
  for (auto& part : out.parts) {
    for (auto& e : part.entries) e.value *= alpha;
  }
  return out;
}

}  // namespace

ConicProblem FromLmiForm(const std::vector<Cone>& cones, const Eigen::VectorXd& c,
                         const SparseBlockMatrix& F0, const std::vector<SparseBlockMatrix>& F) {
  ConicProblem p;
  p.cones = cones;
  p.A0 = Scaled(F0, -1.0);
  p.A = F;
  p.c = c;
  p.Normalize();
  return p;
}

// The SDPA pair is exactly these two forms, so the maps coincide: min <C,X> is (D) with
// A0 = -C, as min c'y s.t. F0 + sum y_i F_i in K is (P) with A0 = -F0.
ConicProblem FromStandardForm(const std::vector<Cone>& cones, const SparseBlockMatrix& C,
                              const std::vector<SparseBlockMatrix>& A, const Eigen::VectorXd& b) {
  return FromLmiForm(cones, b, C, A);
}

}  // namespace certigeo::sdp
