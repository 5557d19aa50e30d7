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

ConicProblem FromStandardForm(const std::vector<Cone>& cones, const SparseBlockMatrix& C,
                              const std::vector<SparseBlockMatrix>& A, const Eigen::VectorXd& b) {
  ConicProblem p;
  p.cones = cones;
  p.A0 = Scaled(C, -1.0);
  p.A = A;
  p.c = b;
  p.Normalize();
  return p;
}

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

}  // namespace certigeo::sdp
