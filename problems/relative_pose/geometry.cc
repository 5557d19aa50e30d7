#include "problems/relative_pose/geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace certigeo::relative_pose {

namespace {

// Tolerances of the degeneracy test, in radians of bearing direction: far below any pixel
// noise, so only exactly (numerically) degenerate inputs are rejected.
constexpr double kIdenticalTol = 1e-9;
constexpr double kExactFitTol = 1e-7;

// Angle between unit vectors, stable for small angles.
double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool AllIdentical(const std::vector<Eigen::Vector3d>& f) {
  for (const auto& v : f) {
    if (Angle(v, f[0]) > kIdenticalTol) return false;
  }
  return true;
}

// Largest angle between f2 and H f1 (normalized) over all matches, for the DLT homography H
// of the bearings; ~0 when one homography (a rotation or a plane) explains every match.
double HomographyFitError(const std::vector<Eigen::Vector3d>& f1,
                          const std::vector<Eigen::Vector3d>& f2) {
  const int n = static_cast<int>(f1.size());
  if (n < 4) return INFINITY;
  Eigen::MatrixXd A(2 * n, 9);
  for (int i = 0; i < n; ++i) {
    // f2 x (H f1) = 0: two independent rows, chosen against the largest coordinate of f2.
    Eigen::Matrix3d S = Skew(f2[i]);
    Eigen::Index big;
    f2[i].cwiseAbs().maxCoeff(&big);
    int r = 0;
    for (int k = 0; k < 3; ++k) {
      if (k == big) continue;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) A(2 * i + r, 3 * a + b) = S(k, a) * f1[i](b);
      }
      ++r;
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = H * f1[i];
    if (p.norm() < 1e-12) return INFINITY;
    const Eigen::Vector3d q = p.normalized();
    worst = std::max(worst, std::min(Angle(q, f2[i]), Angle(-q, f2[i])));
  }
  return worst;
}

}  // namespace

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d RotationFromAngleAxis(const Eigen::Vector3d& r) {
  const double a = r.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

RelativePoseModel ModelFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  RelativePoseModel m;
  m.R = R;
  m.t = t.normalized();
  m.E = Skew(m.t) * R;
  return m;
}

int CountInliers(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                 const Eigen::Matrix3d& E, double epsilon) {
  int c = 0;
  for (size_t i = 0; i < f1.size(); ++i) c += std::abs(f2[i].dot(E * f1[i])) <= epsilon ? 1 : 0;
  return c;
}

Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * Eigen::Vector3d(1, 1, 0).asDiagonal() * svd.matrixV().transpose();
}

std::array<RelativePoseModel, 4> DecomposeEssential(const Eigen::Matrix3d& E) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U = -U;
  if (V.determinant() < 0) V = -V;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d Ra = U * W * V.transpose(), Rb = U * W.transpose() * V.transpose();
  const Eigen::Vector3d t = U.col(2);
  return {ModelFromPose(Ra, t), ModelFromPose(Ra, -t), ModelFromPose(Rb, t),
          ModelFromPose(Rb, -t)};
}

int CountInFront(const std::vector<Eigen::Vector3d>& f1, const std::vector<Eigen::Vector3d>& f2,
                 const std::vector<int>& idx, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  int count = 0;
  for (int i : idx) {
    // Depths (d1, d2) minimizing |d2 f2 - (d1 R f1 + t)|.
    const Eigen::Vector3d a = R * f1[i], b = f2[i];
    Eigen::Matrix2d M;
    M << a.dot(a), -a.dot(b), -a.dot(b), b.dot(b);
    const Eigen::Vector2d rhs(-a.dot(t), b.dot(t));
    if (std::abs(M.determinant()) < 1e-14) continue;  // parallel rays: no depth information
    const Eigen::Vector2d d = M.inverse() * rhs;
    if (d(0) > 0 && d(1) > 0) ++count;
  }
  return count;
}

RelativePoseModel SelectByCheirality(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector3d>& f1,
                                     const std::vector<Eigen::Vector3d>& f2,
                                     const std::vector<int>& idx) {
  const auto candidates = DecomposeEssential(E);
  int best = -1;
  RelativePoseModel chosen = candidates[0];
  for (const auto& c : candidates) {
    const int n = CountInFront(f1, f2, idx, c.R, c.t);
    if (n > best) {
      best = n;
      chosen = c;
    }
  }
  // Keep the sign of the input E (both signs are the same epipolar geometry).
  if ((chosen.E.array() * E.array()).sum() < 0) chosen.E = -chosen.E;
  chosen.E = Skew(chosen.t) * chosen.R;
  return chosen;
}

std::string DegeneracyReason(const std::vector<Eigen::Vector3d>& f1,
                             const std::vector<Eigen::Vector3d>& f2, double epsilon) {
  if (AllIdentical(f1) || AllIdentical(f2)) {
    return "degenerate configuration: all bearings of one view are identical";
  }
  // Zero parallax: the best rotation f2 ~ R f1 (Kabsch) explains every match.
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < f1.size(); ++i) C += f2[i] * f1[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  double worst = 0.0;
  for (size_t i = 0; i < f1.size(); ++i) worst = std::max(worst, (R * f1[i]).cross(f2[i]).norm());
  if (worst <= std::max(kExactFitTol, epsilon)) {
    return "degenerate configuration: zero parallax (every match is explained by a pure "
           "rotation), the translation is undetermined";
  }
  if (HomographyFitError(f1, f2) <= std::max(kExactFitTol, 0.5 * epsilon)) {
    return "degenerate configuration: every match is explained by one homography (a planar "
           "scene), the essential matrix is not unique";
  }
  return "";
}

}  // namespace certigeo::relative_pose
