#include "io/colmap_model.h"

#include <array>
#include <cmath>
#include <sstream>

namespace certigeo::io {
namespace {

struct ModelInfo {
  std::string_view name;
  int num_params;
};

constexpr std::array<ModelInfo, 12> kModels = {{
    {"SIMPLE_PINHOLE", 3},
    {"PINHOLE", 4},
    {"SIMPLE_RADIAL", 4},
    {"RADIAL", 5},
    {"OPENCV", 8},
    {"OPENCV_FISHEYE", 8},
    {"FULL_OPENCV", 12},
    {"FOV", 5},
    {"SIMPLE_RADIAL_FISHEYE", 4},
    {"RADIAL_FISHEYE", 5},
    {"THIN_PRISM_FISHEYE", 12},
    {"RAD_TAN_THIN_PRISM_FISHEYE", 16},
}};

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

std::optional<std::string_view> CameraModelName(int model_id) {
  if (model_id < 0 || model_id >= static_cast<int>(kModels.size())) return std::nullopt;
  return kModels[static_cast<std::size_t>(model_id)].name;
}

std::optional<int> CameraModelIdFromName(std::string_view name) {
  for (std::size_t i = 0; i < kModels.size(); ++i) {
    if (kModels[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> CameraModelNumParams(int model_id) {
  if (model_id < 0 || model_id >= static_cast<int>(kModels.size())) return std::nullopt;
  return kModels[static_cast<std::size_t>(model_id)].num_params;
}

Eigen::Matrix3d RotationMatrix(const ColmapImage& image) {
  Eigen::Quaterniond q(image.qvec(0), image.qvec(1), image.qvec(2), image.qvec(3));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d CameraCenter(const ColmapImage& image) {
  return -RotationMatrix(image).transpose() * image.tvec;
}

Eigen::Vector3d WorldToCamera(const ColmapImage& image, const Eigen::Vector3d& X) {
  return RotationMatrix(image) * X + image.tvec;
}

Status ValidateModel(const ColmapModel& model, const std::string& source) {
  auto fail = [&source](const std::string& what) {
    std::ostringstream os;
    os << source << ": " << what;
    return Status::Error(os.str());
  };
  for (const auto& [id, cam] : model.cameras) {
    std::ostringstream os;
    if (cam.camera_id != id) {
      os << "camera key " << id << " holds camera_id " << cam.camera_id;
      return fail(os.str());
    }
    const auto n = CameraModelNumParams(cam.model_id);
    if (!n) {
      os << "camera " << id << ": unknown camera model id " << cam.model_id;
      return fail(os.str());
    }
    if (static_cast<int>(cam.params.size()) != *n) {
      os << "camera " << id << ": model " << *CameraModelName(cam.model_id) << " needs " << *n
         << " params, has " << cam.params.size();
      return fail(os.str());
    }
    for (double p : cam.params) {
      if (!std::isfinite(p)) {
        os << "camera " << id << ": non-finite parameter";
        return fail(os.str());
      }
    }
  }
  for (const auto& [id, im] : model.images) {
    std::ostringstream os;
    if (im.image_id != id) {
      os << "image key " << id << " holds image_id " << im.image_id;
      return fail(os.str());
    }
    if (!AllFinite(im.qvec) || !AllFinite(im.tvec)) {
      os << "image " << id << ": non-finite pose";
      return fail(os.str());
    }
    if (!(im.qvec.norm() > 1e-12)) {
      os << "image " << id << ": zero quaternion";
      return fail(os.str());
    }
    if (!model.cameras.count(im.camera_id)) {
      os << "image " << id << " (" << im.name << ") references unknown camera " << im.camera_id;
      return fail(os.str());
    }
    for (std::size_t k = 0; k < im.points2D.size(); ++k) {
      const auto& p = im.points2D[k];
      if (!AllFinite(p.xy)) {
        os << "image " << id << ": point2D " << k << " is not finite";
        return fail(os.str());
      }
      if (p.point3D_id < -1 ||
          (p.point3D_id >= 0 && !model.points3D.count(static_cast<std::uint64_t>(p.point3D_id)))) {
        os << "image " << id << ": point2D " << k << " references unknown point3D " << p.point3D_id;
        return fail(os.str());
      }
    }
  }
  for (const auto& [id, pt] : model.points3D) {
    std::ostringstream os;
    if (pt.point3D_id != id) {
      os << "point3D key " << id << " holds point3D_id " << pt.point3D_id;
      return fail(os.str());
    }
    if (!AllFinite(pt.xyz) || !std::isfinite(pt.error)) {
      os << "point3D " << id << ": non-finite coordinates or error";
      return fail(os.str());
    }
    for (const auto& el : pt.track) {
      auto it = model.images.find(el.image_id);
      if (it == model.images.end()) {
        os << "point3D " << id << ": track references unknown image " << el.image_id;
        return fail(os.str());
      }
      if (el.point2D_idx >= it->second.points2D.size()) {
        os << "point3D " << id << ": track references point2D " << el.point2D_idx << " of image "
           << el.image_id << ", which has " << it->second.points2D.size();
        return fail(os.str());
      }
    }
  }
  return Status::Ok();
}

Status ApplySimilarity(ColmapModel* model, double s, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  if (model == nullptr) return Status::Error("ApplySimilarity: null model");
  if (!(std::isfinite(s) && s > 0)) return Status::Error("ApplySimilarity: scale must be finite and > 0");
  if (!R.allFinite() || !t.allFinite()) return Status::Error("ApplySimilarity: non-finite R or t");
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() <= 0) {
    return Status::Error("ApplySimilarity: R is not a rotation (orthonormal with det +1)");
  }
  for (auto& [id, pt] : model->points3D) pt.xyz = s * (R * pt.xyz) + t;
  for (auto& [id, im] : model->images) {
    const Eigen::Matrix3d Rc = RotationMatrix(im) * R.transpose();
    im.tvec = s * im.tvec - Rc * t;
    Eigen::Quaterniond q(Rc);
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;  // canonical sign, as COLMAP stores
    im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  }
  return Status::Ok();
}

}  // namespace certigeo::io
