#include "problems/similarity/similarity_data.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace certigeo::similarity {

namespace {

// Spread() from the scatter matrix sum (p - mean)(p - mean)' of the points.
double SpreadOfScatter(const Eigen::Matrix3d& scatter) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);
  if (!(ev[2] > 0.0)) return 0.0;
  return std::sqrt(ev[1] / ev[2]);
}

// Ratio of the second to the largest singular value of the centred point cloud: ~0 when the
// points lie on a line.
double Spread(const Points& pts, const std::vector<int>& idx) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += pts[i];
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
  return SpreadOfScatter(cov);
}

}  // namespace

bool SimilarityData::Validate(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  if (source.size() != target.size()) {
    *why = "source has " + std::to_string(source.size()) + " points but target has " +
           std::to_string(target.size());
    return false;
  }
  if (source.size() < 3) {
    *why = "a similarity needs at least 3 point pairs, got " + std::to_string(source.size());
    return false;
  }
  if (source.size() > static_cast<size_t>(kMaxSimilarityPairs)) {
    *why = "too many point pairs (" + std::to_string(source.size()) + "): at most " +
           std::to_string(kMaxSimilarityPairs) +
           " are accepted (the pairwise tables grow as N^2); subsample the input";
    return false;
  }
  for (size_t i = 0; i < source.size(); ++i) {
    if (!source[i].allFinite() || !target[i].allFinite()) {
      *why = "point pair " + std::to_string(i) + " has a non-finite coordinate";
      return false;
    }
  }
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) {
    *why = "epsilon must be positive and finite";
    return false;
  }
  if (!(scale_min > 0.0) || !(scale_max >= scale_min) || !std::isfinite(scale_max)) {
    *why = "scale range must satisfy 0 < scale_min <= scale_max < inf";
    return false;
  }
  std::vector<int> all(source.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  // 1e-6, not 1e-9: the eigenvalues of an exactly collinear cloud carry round-off of about
  // 1e-16 of the largest, i.e. a spread of ~1e-8, which used to pass as non-degenerate.
  if (Spread(source, all) < 1e-6) {
    *why = "source points are collinear (or coincident): the rotation is undetermined";
    return false;
  }
  return true;
}

std::vector<double> Residuals(const SimilarityData& data, const SimilarityModel& model) {
  std::vector<double> r(data.source.size());
  for (size_t i = 0; i < r.size(); ++i) r[i] = (model.Apply(data.source[i]) - data.target[i]).norm();
  return r;
}

std::vector<int> InlierSet(const SimilarityData& data, const SimilarityModel& model) {
  std::vector<int> in;
  for (size_t i = 0; i < data.source.size(); ++i) {
    if ((model.Apply(data.source[i]) - data.target[i]).norm() <= data.epsilon) {
      in.push_back(static_cast<int>(i));
    }
  }
  return in;
}

bool FitSimilarity(const SimilarityData& data, const std::vector<int>& idx, SimilarityModel* out) {
  if (idx.size() < 3) return false;
  // Umeyama's least-squares similarity (1991), on fixed-size 3x3 sums.  Eigen::umeyama does the
  // same arithmetic on 3 x k copies of the points and forms the covariance by its blocked
  // general matrix product, where `certigeo bench similarity` spent 11% of its samples (the
  // search refits at every node).  One pass here also gives the source scatter of the
  // degeneracy test, with the same mean and sums as Spread(), so the test decides as before.
  const double k = static_cast<double>(idx.size());
  Eigen::Vector3d mean_src = Eigen::Vector3d::Zero(), mean_dst = Eigen::Vector3d::Zero();
  for (int i : idx) {
    mean_src += data.source[i];
    mean_dst += data.target[i];
  }
  mean_src /= k;
  mean_dst /= k;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();  // source against itself, as in Spread()
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();    // target against source
  double var_src = 0.0;
  for (int i : idx) {
    const Eigen::Vector3d ds = data.source[i] - mean_src;
    scatter += ds * ds.transpose();
    sigma.noalias() += (data.target[i] - mean_dst) * ds.transpose();
    var_src += ds.squaredNorm();
  }
  if (SpreadOfScatter(scatter) < 1e-9) return false;
  sigma /= k;
  var_src /= k;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) sign[2] = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
  const double s = svd.singularValues().dot(sign) / var_src;
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  out->R = R;
  out->scale = std::clamp(s, data.scale_min, data.scale_max);
  // With a clamped scale, the best translation is the centroid difference.
  out->t = mean_dst - out->scale * out->R * mean_src;
  return true;
}

SimilarityModel ProjectToSimilarity(const Eigen::Matrix3d& S, const Eigen::Vector3d& t,
                                    double scale_min, double scale_max) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  SimilarityModel m;
  m.R = svd.matrixU() * D * svd.matrixV().transpose();
  m.scale = std::clamp(svd.singularValues().mean(), scale_min, scale_max);
  m.t = t;
  return m;
}

}  // namespace certigeo::similarity
