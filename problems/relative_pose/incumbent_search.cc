#include "problems/relative_pose/incumbent_search.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/rotation_search.h"

namespace certigeo::relative_pose {

namespace {

// Hartley normalization of image-plane points: centroid at 0, mean distance sqrt(2).
Eigen::Matrix3d Normalizer(const std::vector<Eigen::Vector2d>& p) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<double>(p.size());
  double dist = 0.0;
  for (const auto& q : p) dist += (q - mean).norm();
  dist /= static_cast<double>(p.size());
  const double s = dist > 1e-15 ? std::sqrt(2.0) / dist : 1.0;
  Eigen::Matrix3d T;
  T << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return T;
}

// Essential matrices of a minimal sample of five matches (Nister's solver, from OpenGV: the
// minimal solver the RANSAC peers use, so our incumbent starts at least as well as they do),
// in our convention f2' E f1 = 0 and projected onto the essential manifold.
std::vector<Eigen::Matrix3d> FivePoint(const opengv::relative_pose::CentralRelativeAdapter& adapter,
                                       const std::vector<int>& sample) {
  std::vector<Eigen::Matrix3d> out;
  opengv::essentials_t candidates;
  try {
    candidates = opengv::relative_pose::fivept_nister(adapter, sample);
  } catch (const std::exception&) {
    return out;  // a degenerate sample: no candidates
  }
  for (const Eigen::Matrix3d& Eo : candidates) {
    // OpenGV's E satisfies f1' E f2 = 0 (t, R map viewpoint 2 into viewpoint 1).
    const Eigen::Matrix3d E = ProjectToEssential(Eo.transpose());
    if (E.allFinite()) out.push_back(E);
  }
  return out;
}

}  // namespace

bool EightPoint(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                const std::vector<int>& idx, Eigen::Matrix3d* E) {
  if (idx.size() < 8) return false;
  // Bearings of a narrow field of view make the raw design matrix ill-conditioned: solve in
  // Hartley-normalized image-plane coordinates (needs bearings with positive z).
  std::vector<Eigen::Vector2d> p1, p2;
  for (int i : idx) {
    if (!(f1[i].z() > 1e-6) || !(f2[i].z() > 1e-6)) return false;
    p1.push_back(f1[i].hnormalized());
    p2.push_back(f2[i].hnormalized());
  }
  const Eigen::Matrix3d T1 = Normalizer(p1), T2 = Normalizer(p2);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(std::max<size_t>(idx.size(), 9)), 9);
  A.setZero();
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d a = T1 * p1[k].homogeneous();
    const Eigen::Vector3d b = T2 * p2[k].homogeneous();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) A(static_cast<Eigen::Index>(k), 3 * r + c) = b(r) * a(c);
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s(7) > 1e-12 * s(0))) return false;
  const Eigen::VectorXd e = svd.matrixV().col(8);
  Eigen::Matrix3d M;
  M << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  *E = ProjectToEssential(T2.transpose() * M * T1);
  return E->allFinite();
}

RansacResult RansacEssential(const RelativePoseData& data, std::uint64_t seed,
                             int max_iterations, std::chrono::steady_clock::time_point deadline) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  const int n = data.size();
  std::mt19937_64 rng(seed);
  RansacResult best;
  best.model.E = Eigen::Matrix3d::Zero();
  best.inliers = -1;
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  // OpenGV keeps references to these: they must outlive the adapter.
  const opengv::bearingVectors_t b1(f1.begin(), f1.end()), b2(f2.begin(), f2.end());
  const opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);
  // Minimal samples of five (Nister); the 8-point solver refits on consensus sets.
  const int sample_size = std::min(n, 5);
  int needed = max_iterations;
  for (int it = 0; it < std::min(needed, max_iterations); ++it) {
    if ((it & 15) == 15 && std::chrono::steady_clock::now() >= deadline) break;
    best.iterations = it + 1;
    std::vector<int> sample(all);
    for (int k = 0; k < sample_size; ++k) {
      std::uniform_int_distribution<int> pick(k, n - 1);
      std::swap(sample[k], sample[pick(rng)]);
    }
    sample.resize(sample_size);
    std::vector<Eigen::Matrix3d> candidates;
    if (sample_size == 5) candidates = FivePoint(adapter, sample);
    for (Eigen::Matrix3d E : candidates) {
      std::vector<int> in = InlierSet(data, E);
      // Local optimization: refit on the consensus set while it grows.
      for (int lo = 0; lo < 4; ++lo) {
        Eigen::Matrix3d E2;
        if (!EightPoint(f1, f2, in, &E2)) break;
        std::vector<int> in2 = InlierSet(data, E2);
        if (in2.size() <= in.size()) break;
        E = E2;
        in.swap(in2);
      }
      if (static_cast<int>(in.size()) > best.inliers) {
        best.inliers = static_cast<int>(in.size());
        best.model.E = E;
        const double w = static_cast<double>(in.size()) / n;
        const double p_good = std::pow(w, sample_size);
        if (p_good > 1 - 1e-12) {
          needed = 1;
        } else if (p_good > 0) {
          const double k = std::ceil(std::log(1e-4) / std::log1p(-p_good));
          needed = k < max_iterations ? static_cast<int>(k) : max_iterations;
        }
      }
    }
  }
  if (best.inliers < 0) {
    best.inliers = 0;
    best.model = ModelFromPose(Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitX());
    best.inliers = static_cast<int>(InlierSet(data, best.model.E).size());
    return best;
  }
  const Eigen::Matrix3d E = best.model.E;
  best.model = SelectByCheirality(E, f1, f2, InlierSet(data, E));
  best.inliers = static_cast<int>(InlierSet(data, best.model.E).size());
  ClimbRotations(data, &best.model, &best.inliers, deadline);
  return best;
}

void ClimbRotations(const RelativePoseData& data, RelativePoseModel* model, int* count,
                    std::chrono::steady_clock::time_point deadline) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  // Both rotations of the twisted pair share E: start from each.
  for (const RelativePoseModel& start : DecomposeEssential(model->E)) {
    int c = 0;
    RelativePoseModel cur = BestTranslation(data, f1, f2, start.R, &c);
    for (double step : {0.03, 0.01, 0.003, 0.001, 0.0003}) {
      for (int round = 0; round < 20; ++round) {
        bool moved = false;
        for (int axis = 0; axis < 6; ++axis) {
          if (std::chrono::steady_clock::now() >= deadline) break;
          Eigen::Vector3d w = Eigen::Vector3d::Zero();
          w[axis / 2] = axis % 2 ? -step : step;
          int cc = 0;
          const RelativePoseModel m = BestTranslation(data, f1, f2, RotationFromAngleAxis(w) * cur.R, &cc);
          if (cc > c) {
            c = cc;
            cur = m;
            moved = true;
          }
        }
        if (!moved) break;
      }
    }
    if (c > *count) {
      *count = c;
      *model = SelectByCheirality(cur.E, f1, f2, InlierSet(data, cur.E));
      *count = static_cast<int>(InlierSet(data, model->E).size());
    }
  }
}

}  // namespace certigeo::relative_pose
