// COLMAP BINARY model reader/writer (layout documented in colmap_io.h).
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <type_traits>

#include "io/colmap_internal.h"
#include "io/colmap_io.h"
#include "io/text_util.h"

namespace certigeo::io {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kInvalidPoint3DId = std::numeric_limits<std::uint64_t>::max();
// Minimum encoded sizes, used to reject counts larger than the file before allocating.
constexpr std::size_t kMinCameraBytes = 4 + 4 + 8 + 8;
constexpr std::size_t kMinImageBytes = 4 + 7 * 8 + 4 + 1 + 8;
constexpr std::size_t kPoint2DBytes = 3 * 8;
constexpr std::size_t kMinPoint3DBytes = 8 + 3 * 8 + 3 + 8 + 8;
constexpr std::size_t kTrackElementBytes = 4 + 4;

template <class T>
T FromLittleEndian(T v) {
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

// Cursor over a whole file; every error names the file and the byte offset.
class ByteReader {
 public:
  ByteReader(std::string path, const std::string& data) : path_(std::move(path)), data_(data) {}

  template <class T>
  bool Read(T* out, std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (data_.size() - pos_ < sizeof(T)) {
      std::ostringstream os;
      os << "truncated file: need " << sizeof(T) << " bytes for " << what << ", " << data_.size() - pos_
         << " left";
      Fail(os.str());
      return false;
    }
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    *out = FromLittleEndian(v);
    pos_ += sizeof(T);
    return true;
  }
  bool ReadFinite(double* out, std::string_view what) {
    const std::size_t at = pos_;
    if (!Read(out, what)) return false;
    if (!std::isfinite(*out)) {
      std::ostringstream os;
      os << what << " is not finite (NaN/inf)";
      FailAt(at, os.str());
      return false;
    }
    return true;
  }
  // Reads a count and checks count * min_bytes fits in the rest of the file.
  bool ReadCount(std::uint64_t* n, std::size_t min_bytes, std::string_view what) {
    const std::size_t at = pos_;
    if (!Read(n, what)) return false;
    if (*n > (data_.size() - pos_) / min_bytes) {
      std::ostringstream os;
      os << what << " = " << *n << " exceeds the file size (" << data_.size() - pos_
         << " bytes left, >= " << min_bytes << " bytes each)";
      FailAt(at, os.str());
      return false;
    }
    return true;
  }
  bool ReadCString(std::string* out, std::string_view what) {
    const auto end = data_.find('\0', pos_);
    if (end == std::string::npos) {
      std::ostringstream os;
      os << "truncated file: " << what << " has no terminating NUL";
      Fail(os.str());
      return false;
    }
    out->assign(data_, pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }
  bool ExpectEnd() {
    if (pos_ != data_.size()) {
      std::ostringstream os;
      os << data_.size() - pos_ << " trailing bytes after the last record";
      Fail(os.str());
      return false;
    }
    return true;
  }
  void FailAt(std::size_t at, const std::string& what) {
    std::ostringstream os;
    os << path_ << "@" << at << ": " << what;
    error_ = os.str();
  }
  void Fail(const std::string& what) { FailAt(pos_, what); }
  std::size_t pos() const { return pos_; }
  Status status() const { return Status::Error(error_); }

 private:
  std::string path_;
  const std::string& data_;
  std::size_t pos_ = 0;
  std::string error_;
};

Status ReadCamerasBinary(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto data = detail::ReadFile(path, &why);
  if (!data) return Status::Error(why);
  ByteReader r(path, *data);
  std::uint64_t n = 0;
  if (!r.ReadCount(&n, kMinCameraBytes, "number of cameras")) return r.status();
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t at = r.pos();
    ColmapCamera cam;
    std::int32_t model_id = 0;
    if (!r.Read(&cam.camera_id, "camera_id") || !r.Read(&model_id, "model_id")) return r.status();
    const auto np = CameraModelNumParams(model_id);
    if (!np) {
      std::ostringstream os;
      os << "camera " << cam.camera_id << ": unknown camera model id " << model_id;
      r.FailAt(at, os.str());
      return r.status();
    }
    cam.model_id = model_id;
    if (!r.Read(&cam.width, "width") || !r.Read(&cam.height, "height")) return r.status();
    cam.params.resize(static_cast<std::size_t>(*np));
    for (auto& p : cam.params) {
      if (!r.ReadFinite(&p, "camera parameter")) return r.status();
    }
    if (!model->cameras.emplace(cam.camera_id, cam).second) {
      std::ostringstream os;
      os << "duplicate camera_id " << cam.camera_id;
      r.FailAt(at, os.str());
      return r.status();
    }
  }
  if (!r.ExpectEnd()) return r.status();
  return Status::Ok();
}

Status ReadImagesBinary(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto data = detail::ReadFile(path, &why);
  if (!data) return Status::Error(why);
  ByteReader r(path, *data);
  std::uint64_t n = 0;
  if (!r.ReadCount(&n, kMinImageBytes, "number of images")) return r.status();
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t at = r.pos();
    ColmapImage im;
    if (!r.Read(&im.image_id, "image_id")) return r.status();
    for (int k = 0; k < 4; ++k) {
      if (!r.ReadFinite(&im.qvec(k), "quaternion")) return r.status();
    }
    for (int k = 0; k < 3; ++k) {
      if (!r.ReadFinite(&im.tvec(k), "translation")) return r.status();
    }
    if (!(im.qvec.norm() > 1e-12)) {
      r.FailAt(at, "quaternion is zero");
      return r.status();
    }
    const std::size_t cam_at = r.pos();
    if (!r.Read(&im.camera_id, "camera_id")) return r.status();
    if (!model->cameras.count(im.camera_id)) {
      std::ostringstream os;
      os << "image " << im.image_id << " references unknown camera_id " << im.camera_id;
      r.FailAt(cam_at, os.str());
      return r.status();
    }
    if (!r.ReadCString(&im.name, "image name")) return r.status();
    std::uint64_t m = 0;
    if (!r.ReadCount(&m, kPoint2DBytes, "number of points2D")) return r.status();
    im.points2D.resize(static_cast<std::size_t>(m));
    for (auto& p : im.points2D) {
      std::uint64_t pid = 0;
      if (!r.ReadFinite(&p.xy.x(), "point2D x") || !r.ReadFinite(&p.xy.y(), "point2D y")) return r.status();
      const std::size_t pid_at = r.pos();
      if (!r.Read(&pid, "point3D_id")) return r.status();
      if (pid == kInvalidPoint3DId) {
        p.point3D_id = -1;
      } else if (pid > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        r.FailAt(pid_at, "point3D_id out of range");
        return r.status();
      } else {
        p.point3D_id = static_cast<std::int64_t>(pid);
      }
    }
    const std::uint32_t key = im.image_id;
    if (!model->images.emplace(key, std::move(im)).second) {
      std::ostringstream os;
      os << "duplicate image_id " << key;
      r.FailAt(at, os.str());
      return r.status();
    }
  }
  if (!r.ExpectEnd()) return r.status();
  return Status::Ok();
}

Status ReadPoints3DBinary(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto data = detail::ReadFile(path, &why);
  if (!data) return Status::Error(why);
  ByteReader r(path, *data);
  std::uint64_t n = 0;
  if (!r.ReadCount(&n, kMinPoint3DBytes, "number of points3D")) return r.status();
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t at = r.pos();
    ColmapPoint3D pt;
    if (!r.Read(&pt.point3D_id, "point3D_id")) return r.status();
    for (int k = 0; k < 3; ++k) {
      if (!r.ReadFinite(&pt.xyz(k), "point coordinate")) return r.status();
    }
    for (auto& c : pt.rgb) {
      if (!r.Read(&c, "color")) return r.status();
    }
    if (!r.ReadFinite(&pt.error, "reprojection error")) return r.status();
    std::uint64_t len = 0;
    if (!r.ReadCount(&len, kTrackElementBytes, "track length")) return r.status();
    pt.track.resize(static_cast<std::size_t>(len));
    for (auto& el : pt.track) {
      if (!r.Read(&el.image_id, "track image_id") || !r.Read(&el.point2D_idx, "track point2D_idx")) {
        return r.status();
      }
    }
    const std::uint64_t key = pt.point3D_id;
    if (!model->points3D.emplace(key, std::move(pt)).second) {
      std::ostringstream os;
      os << "duplicate point3D_id " << key;
      r.FailAt(at, os.str());
      return r.status();
    }
  }
  if (!r.ExpectEnd()) return r.status();
  return Status::Ok();
}

template <class T>
void Put(std::string* out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  v = FromLittleEndian(v);  // byte swap is its own inverse
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out->append(b, sizeof(T));
}

}  // namespace

Result<ColmapModel> ReadColmapModelBinary(const std::string& dir) {
  ColmapModel model;
  const fs::path d(dir);
  if (auto s = ReadCamerasBinary((d / "cameras.bin").string(), &model); !s) return s;
  if (auto s = ReadImagesBinary((d / "images.bin").string(), &model); !s) return s;
  if (auto s = ReadPoints3DBinary((d / "points3D.bin").string(), &model); !s) return s;
  if (auto s = ValidateModel(model, dir); !s) return s;
  return model;
}

namespace detail {

Status WriteColmapModelBinary(const ColmapModel& model, const std::string& dir) {
  for (const auto& [id, im] : model.images) {
    if (im.name.find('\0') != std::string::npos) {
      std::ostringstream os;
      os << "image " << id << ": name contains NUL, cannot be written as binary";
      return Status::Error(os.str());
    }
  }
  const fs::path d(dir);
  {
    std::string out;
    Put<std::uint64_t>(&out, model.cameras.size());
    for (const auto& [id, cam] : model.cameras) {
      Put<std::uint32_t>(&out, id);
      Put<std::int32_t>(&out, cam.model_id);
      Put<std::uint64_t>(&out, cam.width);
      Put<std::uint64_t>(&out, cam.height);
      for (double p : cam.params) Put<double>(&out, p);
    }
    if (auto s = WriteBytes((d / "cameras.bin").string(), out); !s) return s;
  }
  {
    std::string out;
    Put<std::uint64_t>(&out, model.images.size());
    for (const auto& [id, im] : model.images) {
      Put<std::uint32_t>(&out, id);
      for (int k = 0; k < 4; ++k) Put<double>(&out, im.qvec(k));
      for (int k = 0; k < 3; ++k) Put<double>(&out, im.tvec(k));
      Put<std::uint32_t>(&out, im.camera_id);
      out += im.name;
      out.push_back('\0');
      Put<std::uint64_t>(&out, im.points2D.size());
      for (const auto& p : im.points2D) {
        Put<double>(&out, p.xy.x());
        Put<double>(&out, p.xy.y());
        Put<std::uint64_t>(&out, p.point3D_id < 0 ? kInvalidPoint3DId : static_cast<std::uint64_t>(p.point3D_id));
      }
    }
    if (auto s = WriteBytes((d / "images.bin").string(), out); !s) return s;
  }
  {
    std::string out;
    Put<std::uint64_t>(&out, model.points3D.size());
    for (const auto& [id, pt] : model.points3D) {
      Put<std::uint64_t>(&out, id);
      for (int k = 0; k < 3; ++k) Put<double>(&out, pt.xyz(k));
      for (auto c : pt.rgb) Put<std::uint8_t>(&out, c);
      Put<double>(&out, pt.error);
      Put<std::uint64_t>(&out, pt.track.size());
      for (const auto& el : pt.track) {
        Put<std::uint32_t>(&out, el.image_id);
        Put<std::uint32_t>(&out, el.point2D_idx);
      }
    }
    if (auto s = WriteBytes((d / "points3D.bin").string(), out); !s) return s;
  }
  return Status::Ok();
}

}  // namespace detail
}  // namespace certigeo::io
