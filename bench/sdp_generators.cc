// certigeo::bench — project-shaped SDP generators (see sdp_generators.h).
#include "bench/sdp_generators.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>

namespace certigeo::bench {

namespace {

/// Portable random numbers: mt19937_64 is specified exactly; the transforms below are ours.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box-Muller, one value per call).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// Uniform integer in [0, n).
  int Index(int n) { return static_cast<int>(gen_() % static_cast<std::uint64_t>(n)); }

 private:
  std::mt19937_64 gen_;
};

Eigen::Matrix3d RandomRotation(Rng* rng) {
  Eigen::Vector4d q;
  for (int i = 0; i < 4; ++i) q(i) = rng->Normal();
  q.normalize();
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

double MinEig(const Eigen::Matrix4d& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

/// Adds the upper triangle of the symmetric 4x4 `M` (scaled) to block `block` of `S`.
void AddSymmetric4(const Eigen::Matrix4d& M, int block, sdp::SparseBlockMatrix* S) {
  for (int i = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j)
      if (M(i, j) != 0.0) S->Add(block, i, j, M(i, j));
}

}  // namespace

Eigen::Matrix4d OrbitopeMap(const Eigen::Matrix3d& R) {
  // 0-based R(i, j) = R_{i+1, j+1} of the formula in the header's reference.
  const double r11 = R(0, 0), r12 = R(0, 1), r13 = R(0, 2);
  const double r21 = R(1, 0), r22 = R(1, 1), r23 = R(1, 2);
  const double r31 = R(2, 0), r32 = R(2, 1), r33 = R(2, 2);
  Eigen::Matrix4d L;
  L << r11 + r22 + r33, r32 - r23, r13 - r31, r21 - r12,
      r32 - r23, r11 - r22 - r33, r21 + r12, r13 + r31,
      r13 - r31, r21 + r12, r22 - r11 - r33, r32 + r23,
      r21 - r12, r13 + r31, r32 + r23, r33 - r11 - r22;
  return L;
}

bool CheckOrbitopeMap(std::string* why) {
  const Eigen::Matrix4d I4 = Eigen::Matrix4d::Identity();
  std::ostringstream msg;
  bool ok = true;
  const double e_id = MinEig(I4 + OrbitopeMap(Eigen::Matrix3d::Identity()));
  if (e_id < -1e-12) {
    ok = false;
    msg << "R = I: min eig " << e_id << "; ";
  }
  Rng rng(20240611);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix3d R = RandomRotation(&rng);
    const double e = MinEig(I4 + OrbitopeMap(R));
    const double e_out = MinEig(I4 + OrbitopeMap(1.1 * R));
    if (e < -1e-12) {
      ok = false;
      msg << "rotation " << k << ": min eig " << e << "; ";
    }
    if (!(e_out < -1e-3)) {
      ok = false;
      msg << "1.1 * rotation " << k << " not cut off (min eig " << e_out << "); ";
    }
  }
  if (!ok && why) *why = msg.str();
  return ok;
}

sdp::ConicProblem MakeOrbitopeFit(int num_residuals, bool as_lmi, std::uint64_t seed) {
  constexpr int kR = 0, kT = 9, kS = 12, kVars = 13;
  Rng rng(seed);
  const Eigen::Matrix3d R_true = RandomRotation(&rng);
  Eigen::Vector3d t_true;
  for (int i = 0; i < 3; ++i) t_true(i) = rng.Uniform(-1.0, 1.0);

  sdp::ConicProblem p;
  p.c = Eigen::VectorXd::Zero(kVars);
  p.c(kS) = 1.0;
  p.A.resize(kVars);
  // Block 0: I4 + L(R) >= 0, i.e. sum_k r_k L(E_k) - (-I4).
  p.cones.push_back({sdp::ConeKind::PSD, 4});
  for (int i = 0; i < 4; ++i) p.A0.Add(0, i, i, -1.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
      E(i, j) = 1.0;
      AddSymmetric4(OrbitopeMap(E), 0, &p.A[kR + 3 * i + j]);
    }
  // Residual blocks: (s, R u + t - v) in SOC_4, or [s I3, r; r', s] >= 0.
  for (int n = 0; n < num_residuals; ++n) {
    Eigen::Vector3d u;
    for (int i = 0; i < 3; ++i) u(i) = rng.Uniform(-1.0, 1.0);
    Eigen::Vector3d v = R_true * u + t_true;
    for (int i = 0; i < 3; ++i) v(i) += 0.01 * rng.Normal();
    const int b = p.num_blocks();
    p.cones.push_back({as_lmi ? sdp::ConeKind::PSD : sdp::ConeKind::SecondOrder, 4});
    // Position of residual component i (and of s) inside the block.
    auto add_res = [&](int var, int i, double value) {
      if (as_lmi) {
        p.A[var].Add(b, i, 3, value);
      } else {
        p.A[var].Add(b, i + 1, i + 1, value);
      }
    };
    if (as_lmi) {
      for (int i = 0; i < 4; ++i) p.A[kS].Add(b, i, i, 1.0);
    } else {
      p.A[kS].Add(b, 0, 0, 1.0);
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) add_res(kR + 3 * i + j, i, u(j));
      add_res(kT + i, i, 1.0);
      // Z = ... - A0 must contain -v_i.
      if (as_lmi) {
        p.A0.Add(b, i, 3, v(i));
      } else {
        p.A0.Add(b, i + 1, i + 1, v(i));
      }
    }
  }
  p.Normalize();
  return p;
}

namespace {

// The standard-form generators' common end: A0 dense random symmetric (one normal per upper
// entry, row by row), then c_k = <A_k, I> (the trace: diagonal entries), so X0 = I is feasible.
void AddRandomObjectiveAndTraceRhs(int n, Rng* rng, sdp::ConicProblem* p) {
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) p->A0.Add(0, i, j, rng->Normal());
  p->Normalize();
  for (std::size_t k = 0; k < p->A.size(); ++k)
    for (const auto& part : p->A[k].parts)
      for (const auto& e : part.entries)
        if (e.row == e.col) p->c(static_cast<Eigen::Index>(k)) += e.value;
}

}  // namespace

sdp::ConicProblem MakeRandomStandardSdp(int n, int m, int nnz_per, std::uint64_t seed) {
  Rng rng(seed);
  sdp::ConicProblem p;
  p.cones.push_back({sdp::ConeKind::PSD, n});
  p.A.resize(static_cast<std::size_t>(m));
  p.c = Eigen::VectorXd::Zero(m);
  // Upper-triangle positions, shuffled: position k is private to constraint k + 1.
  std::vector<std::pair<int, int>> pos;
  pos.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1) / 2);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) pos.emplace_back(i, j);
  for (std::size_t k = pos.size() - 1; k > 0; --k) {
    const auto r = static_cast<std::size_t>(rng.Index(static_cast<int>(k + 1)));
    std::swap(pos[k], pos[r]);
  }
  const int npos = static_cast<int>(pos.size());
  for (int i = 0; i < n; ++i) p.A[0].Add(0, i, i, 1.0);
  for (int k = 1; k < m; ++k) {
    auto& Ak = p.A[static_cast<std::size_t>(k)];
    for (int e = 0; e < nnz_per; ++e) {
      const auto& [i, j] = pos[static_cast<std::size_t>(e == 0 ? k - 1 : rng.Index(npos))];
      Ak.Add(0, i, j, rng.Uniform(0.5, 1.5) * (rng.Uniform() < 0.5 ? -1.0 : 1.0));
    }
  }
  AddRandomObjectiveAndTraceRhs(n, &rng, &p);
  return p;
}

sdp::ConicProblem MakeDenseStandardSdp(int n, int m, std::uint64_t seed) {
  Rng rng(seed);
  sdp::ConicProblem p;
  p.cones.push_back({sdp::ConeKind::PSD, n});
  p.A.resize(static_cast<std::size_t>(m));
  p.c = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < n; ++i) p.A[0].Add(0, i, i, 1.0);
  for (int k = 1; k < m; ++k) {
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) p.A[static_cast<std::size_t>(k)].Add(0, i, j, rng.Normal());
  }
  AddRandomObjectiveAndTraceRhs(n, &rng, &p);
  return p;
}

sdp::ConicProblem MakeTrivialSdp() {
  sdp::ConicProblem p;
  p.cones.push_back({sdp::ConeKind::PSD, 1});
  p.c = Eigen::VectorXd::Ones(1);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A0.Add(0, 0, 0, 1.0);
  p.Normalize();
  return p;
}

}  // namespace certigeo::bench
