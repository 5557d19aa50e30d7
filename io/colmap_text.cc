// COLMAP TEXT model reader/writer, plus the format-detecting ReadColmapModel / WriteColmapModel.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/colmap_io.h"
#include "io/colmap_internal.h"
#include "io/text_util.h"

namespace certigeo::io {
namespace {

namespace fs = std::filesystem;
using detail::LineError;
using detail::ParseDouble;
using detail::ParseFinite;
using detail::Trim;

bool IsSkippable(std::string_view trimmed) { return trimmed.empty() || trimmed.front() == '#'; }

std::string Quoted(std::string_view field, std::string_view tok, std::string_view what) {
  std::ostringstream os;
  os << field << ": '" << tok << "' " << what;
  return os.str();
}

Status ReadCamerasText(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Status::Error(why);
  const auto lines = detail::SplitLines(*text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto t = Trim(lines[i]);
    if (IsSkippable(t)) continue;
    const auto tok = detail::SplitBlanks(t);
    if (tok.size() < 4) return LineError(path, ln, "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
    ColmapCamera cam;
    const auto id = detail::ParseUint32(tok[0]);
    if (!id) return LineError(path, ln, Quoted("CAMERA_ID", tok[0], "is not a 32-bit unsigned integer"));
    cam.camera_id = *id;
    const auto model_id = CameraModelIdFromName(tok[1]);
    if (!model_id) return LineError(path, ln, Quoted("MODEL", tok[1], "is an unknown camera model"));
    cam.model_id = *model_id;
    const auto w = detail::ParseUint64(tok[2]);
    const auto h = detail::ParseUint64(tok[3]);
    if (!w) return LineError(path, ln, Quoted("WIDTH", tok[2], "is not an unsigned integer"));
    if (!h) return LineError(path, ln, Quoted("HEIGHT", tok[3], "is not an unsigned integer"));
    cam.width = *w;
    cam.height = *h;
    const int n = *CameraModelNumParams(cam.model_id);
    if (tok.size() - 4 != static_cast<std::size_t>(n)) {
      std::ostringstream os;
      os << "model " << tok[1] << " needs " << n << " params, line has " << tok.size() - 4;
      return LineError(path, ln, os.str());
    }
    cam.params.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      if (!ParseFinite(tok[4 + static_cast<std::size_t>(k)], &cam.params[static_cast<std::size_t>(k)], &why,
                       "PARAMS")) {
        return LineError(path, ln, why);
      }
    }
    if (!model->cameras.emplace(cam.camera_id, cam).second) {
      std::ostringstream os;
      os << "duplicate CAMERA_ID " << cam.camera_id;
      return LineError(path, ln, os.str());
    }
  }
  return Status::Ok();
}

Status ReadImagesText(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Status::Error(why);
  const auto lines = detail::SplitLines(*text);
  static constexpr std::string_view kPoseFields[7] = {"QW", "QX", "QY", "QZ", "TX", "TY", "TZ"};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto t = Trim(lines[i]);
    if (IsSkippable(t)) continue;
    const auto tok = detail::SplitBlanks(t);
    if (tok.size() < 10) {
      return LineError(path, ln, "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    }
    ColmapImage im;
    const auto id = detail::ParseUint32(tok[0]);
    if (!id) return LineError(path, ln, Quoted("IMAGE_ID", tok[0], "is not a 32-bit unsigned integer"));
    im.image_id = *id;
    double pose[7];
    for (std::size_t k = 0; k < 7; ++k) {
      if (!ParseFinite(tok[1 + k], &pose[k], &why, kPoseFields[k])) return LineError(path, ln, why);
    }
    im.qvec = Eigen::Vector4d(pose[0], pose[1], pose[2], pose[3]);
    im.tvec = Eigen::Vector3d(pose[4], pose[5], pose[6]);
    if (!(im.qvec.norm() > 1e-12)) return LineError(path, ln, "quaternion is zero");
    const auto cam = detail::ParseUint32(tok[8]);
    if (!cam) return LineError(path, ln, Quoted("CAMERA_ID", tok[8], "is not a 32-bit unsigned integer"));
    im.camera_id = *cam;
    if (!model->cameras.count(im.camera_id)) {
      std::ostringstream os;
      os << "image " << im.image_id << " references unknown CAMERA_ID " << im.camera_id;
      return LineError(path, ln, os.str());
    }
    // NAME is the rest of the line (COLMAP names have no blanks, but be tolerant).
    im.name = std::string(Trim(t.substr(static_cast<std::size_t>(tok[9].data() - t.data()))));
    // The POINTS2D line follows immediately (it is empty for an image without observations).
    if (i + 1 >= lines.size()) {
      std::ostringstream os;
      os << "image " << im.image_id << ": missing POINTS2D line (file truncated?)";
      return LineError(path, ln, os.str());
    }
    ++i;
    const std::size_t pln = i + 1;
    const auto ptok = detail::SplitBlanks(lines[i]);
    if (!ptok.empty() && ptok.front().front() == '#') {
      return LineError(path, pln, "expected the POINTS2D line, found a comment");
    }
    if (ptok.size() % 3 != 0) {
      std::ostringstream os;
      os << "POINTS2D: " << ptok.size() << " values, not a multiple of 3 (X Y POINT3D_ID)";
      return LineError(path, pln, os.str());
    }
    im.points2D.resize(ptok.size() / 3);
    for (std::size_t k = 0; k < im.points2D.size(); ++k) {
      auto& p = im.points2D[k];
      if (!ParseFinite(ptok[3 * k], &p.xy.x(), &why, "X") || !ParseFinite(ptok[3 * k + 1], &p.xy.y(), &why, "Y")) {
        return LineError(path, pln, why);
      }
      const auto pid = detail::ParseInt64(ptok[3 * k + 2]);
      if (!pid || *pid < -1) {
        return LineError(path, pln, Quoted("POINT3D_ID", ptok[3 * k + 2], "is not -1 or a non-negative integer"));
      }
      p.point3D_id = *pid;
    }
    const std::uint32_t key = im.image_id;
    if (!model->images.emplace(key, std::move(im)).second) {
      std::ostringstream os;
      os << "duplicate IMAGE_ID " << key;
      return LineError(path, ln, os.str());
    }
  }
  return Status::Ok();
}

Status ReadPoints3DText(const std::string& path, ColmapModel* model) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Status::Error(why);
  const auto lines = detail::SplitLines(*text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto t = Trim(lines[i]);
    if (IsSkippable(t)) continue;
    const auto tok = detail::SplitBlanks(t);
    if (tok.size() < 8) return LineError(path, ln, "expected POINT3D_ID X Y Z R G B ERROR TRACK[]");
    if ((tok.size() - 8) % 2 != 0) {
      return LineError(path, ln, "TRACK[] has an odd number of values (expected IMAGE_ID POINT2D_IDX pairs)");
    }
    ColmapPoint3D pt;
    const auto id = detail::ParseUint64(tok[0]);
    if (!id) return LineError(path, ln, Quoted("POINT3D_ID", tok[0], "is not an unsigned integer"));
    pt.point3D_id = *id;
    static constexpr std::string_view kXyz[3] = {"X", "Y", "Z"};
    static constexpr std::string_view kRgb[3] = {"R", "G", "B"};
    for (int k = 0; k < 3; ++k) {
      if (!ParseFinite(tok[1 + static_cast<std::size_t>(k)], &pt.xyz(k), &why, kXyz[k])) {
        return LineError(path, ln, why);
      }
      const auto c = detail::ParseUint32(tok[4 + static_cast<std::size_t>(k)]);
      if (!c || *c > 255) {
        return LineError(path, ln, Quoted(kRgb[k], tok[4 + static_cast<std::size_t>(k)], "is not an integer in [0, 255]"));
      }
      pt.rgb[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(*c);
    }
    if (!ParseFinite(tok[7], &pt.error, &why, "ERROR")) return LineError(path, ln, why);
    pt.track.resize((tok.size() - 8) / 2);
    for (std::size_t k = 0; k < pt.track.size(); ++k) {
      const auto im = detail::ParseUint32(tok[8 + 2 * k]);
      const auto idx = detail::ParseUint32(tok[9 + 2 * k]);
      if (!im) return LineError(path, ln, Quoted("TRACK IMAGE_ID", tok[8 + 2 * k], "is not a 32-bit unsigned integer"));
      if (!idx) return LineError(path, ln, Quoted("TRACK POINT2D_IDX", tok[9 + 2 * k], "is not a 32-bit unsigned integer"));
      pt.track[k] = {*im, *idx};
    }
    const std::uint64_t key = pt.point3D_id;
    if (!model->points3D.emplace(key, std::move(pt)).second) {
      std::ostringstream os;
      os << "duplicate POINT3D_ID " << key;
      return LineError(path, ln, os.str());
    }
  }
  return Status::Ok();
}

Status CheckTextName(const ColmapImage& im) {
  if (im.name.empty() || Trim(im.name).size() != im.name.size() ||
      im.name.find_first_of("\n\r") != std::string::npos) {
    std::ostringstream os;
    os << "image " << im.image_id << ": name '" << im.name
       << "' cannot be written as text (empty, leading/trailing blanks or line break)";
    return Status::Error(os.str());
  }
  return Status::Ok();
}

Status WriteFile(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    std::ostringstream os;
    os << path << ": cannot open for writing";
    return Status::Error(os.str());
  }
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) {
    std::ostringstream os;
    os << path << ": write failed";
    return Status::Error(os.str());
  }
  return Status::Ok();
}

Status WriteColmapModelText(const ColmapModel& model, const std::string& dir) {
  using detail::FormatDouble;
  for (const auto& [id, im] : model.images) {
    if (auto s = CheckTextName(im); !s) return s;
  }
  {
    std::ostringstream os;
    os << "# Camera list with one line of data per camera:\n"
       << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
       << "# Number of cameras: " << model.cameras.size() << "\n";
    for (const auto& [id, cam] : model.cameras) {
      os << id << ' ' << *CameraModelName(cam.model_id) << ' ' << cam.width << ' ' << cam.height;
      for (double p : cam.params) os << ' ' << FormatDouble(p);
      os << '\n';
    }
    if (auto s = WriteFile((fs::path(dir) / "cameras.txt").string(), os.str()); !s) return s;
  }
  {
    std::size_t nobs = 0;
    for (const auto& [id, im] : model.images) {
      for (const auto& p : im.points2D) nobs += p.point3D_id >= 0 ? 1 : 0;
    }
    std::ostringstream os;
    os << "# Image list with two lines of data per image:\n"
       << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
       << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
       << "# Number of images: " << model.images.size() << ", mean observations per image: "
       << (model.images.empty() ? 0.0 : static_cast<double>(nobs) / static_cast<double>(model.images.size()))
       << "\n";
    for (const auto& [id, im] : model.images) {
      os << id;
      for (int k = 0; k < 4; ++k) os << ' ' << FormatDouble(im.qvec(k));
      for (int k = 0; k < 3; ++k) os << ' ' << FormatDouble(im.tvec(k));
      os << ' ' << im.camera_id << ' ' << im.name << '\n';
      for (std::size_t k = 0; k < im.points2D.size(); ++k) {
        const auto& p = im.points2D[k];
        if (k) os << ' ';
        os << FormatDouble(p.xy.x()) << ' ' << FormatDouble(p.xy.y()) << ' ' << p.point3D_id;
      }
      os << '\n';
    }
    if (auto s = WriteFile((fs::path(dir) / "images.txt").string(), os.str()); !s) return s;
  }
  {
    std::size_t ntrack = 0;
    for (const auto& [id, pt] : model.points3D) ntrack += pt.track.size();
    std::ostringstream os;
    os << "# 3D point list with one line of data per point:\n"
       << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
       << "# Number of points: " << model.points3D.size() << ", mean track length: "
       << (model.points3D.empty() ? 0.0
                                  : static_cast<double>(ntrack) / static_cast<double>(model.points3D.size()))
       << "\n";
    for (const auto& [id, pt] : model.points3D) {
      os << id;
      for (int k = 0; k < 3; ++k) os << ' ' << FormatDouble(pt.xyz(k));
      for (int k = 0; k < 3; ++k) os << ' ' << static_cast<unsigned>(pt.rgb[static_cast<std::size_t>(k)]);
      os << ' ' << FormatDouble(pt.error);
      for (const auto& el : pt.track) os << ' ' << el.image_id << ' ' << el.point2D_idx;
      os << '\n';
    }
    if (auto s = WriteFile((fs::path(dir) / "points3D.txt").string(), os.str()); !s) return s;
  }
  return Status::Ok();
}

}  // namespace

namespace detail {
Status WriteBytes(const std::string& path, const std::string& data) { return WriteFile(path, data); }
}  // namespace detail

Result<ColmapModel> ReadColmapModelText(const std::string& dir) {
  ColmapModel model;
  const fs::path d(dir);
  if (auto s = ReadCamerasText((d / "cameras.txt").string(), &model); !s) return s;
  if (auto s = ReadImagesText((d / "images.txt").string(), &model); !s) return s;
  if (auto s = ReadPoints3DText((d / "points3D.txt").string(), &model); !s) return s;
  if (auto s = ValidateModel(model, dir); !s) return s;
  return model;
}

Result<ColmapModel> ReadColmapModel(const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  if (!fs::is_directory(d, ec)) {
    std::string msg = dir;
    msg += ": not a directory";
    return Result<ColmapModel>::Error(std::move(msg));
  }
  auto have = [&](const char* name) { return fs::is_regular_file(d / name, ec); };
  const bool bin = have("cameras.bin") && have("images.bin") && have("points3D.bin");
  if (bin) return ReadColmapModelBinary(dir);
  const bool txt = have("cameras.txt") && have("images.txt") && have("points3D.txt");
  if (txt) return ReadColmapModelText(dir);
  std::ostringstream os;
  os << dir << ": no complete COLMAP model; missing:";
  for (const char* n : {"cameras", "images", "points3D"}) {
    for (const char* ext : {".bin", ".txt"}) {
      std::string f = n;
      f += ext;
      if (!have(f.c_str())) os << ' ' << f;
    }
  }
  return Result<ColmapModel>::Error(os.str());
}

Status WriteColmapModel(const ColmapModel& model, const std::string& dir, ColmapFormat format) {
  if (auto s = ValidateModel(model, "WriteColmapModel"); !s) return s;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) {
    std::string msg = dir;
    msg += ": cannot create output directory";
    return Status::Error(std::move(msg));
  }
  return format == ColmapFormat::kText ? WriteColmapModelText(model, dir) : detail::WriteColmapModelBinary(model, dir);
}

}  // namespace certigeo::io
