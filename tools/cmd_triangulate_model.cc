// `certigeo triangulate-model --model DIR [--out DIR]`: re-triangulates every track of a COLMAP
// model with certified robust triangulation (problems/triangulation), on all cores, and writes
// the model with the new points3D plus a per-point report (report.csv, or report.jsonl).
//
// Inputs besides COLMAP: `--strecha DIR` (Strecha ground-truth cameras + the derived tracks.txt,
// ../shared/data/strecha_*), `--oxford DIR` (the VGG Model House: P matrices + n-view corners).
// Observations of distorted COLMAP cameras (SIMPLE_RADIAL, RADIAL, OPENCV) are undistorted to the
// pinhole with the same focal length and principal point, so thresholds are in those pixels.
//
// Exit code: 0 when every solvable track is certified, 1 when some are not, 2 on bad input.
// Tracks that cannot be posed (fewer views than --min-track-length, an invalid problem) are
// reported and keep their input point; they do not change the exit code.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "io/colmap_io.h"
#include "io/strecha.h"
#include "problems/triangulation/triangulation.h"
#include "problems/triangulation/triangulation_json.h"
#include "tools/commands.h"
#include "tools/json_util.h"
#include "tools/verbosity.h"

namespace certigeo::cli::cmd_triangulate_model {

namespace {

namespace fs = std::filesystem;
namespace tri = certigeo::triangulation;
using Clock = std::chrono::steady_clock;

constexpr const char* kCmd = "certigeo triangulate-model";

struct Args {
  std::string model_dir, strecha_dir, oxford_dir, out_dir;
  int threads = 0;
  double threshold_px = 10.0;
  std::string relaxation = "auto";
  int min_track_length = 2;
  double time_limit_s = 0.0;
  int max_tracks = 0;
  std::vector<std::uint64_t> tracks;  ///< only these point3D ids (empty: all)
  std::string export_problems_dir;    ///< write each solved track as a `certigeo solve` file
  bool text = false, jsonl = false, json = false, quiet = false;
};

/// A model plus the pinhole intrinsics of every image (Oxford's K may carry skew, which a
/// COLMAP camera cannot hold, so K lives next to the model rather than in it).
struct Scene {
  io::ColmapModel model;
  std::map<std::uint32_t, Eigen::Matrix3d> K;  ///< by image_id
  bool binary_input = false;
  bool mirrored_z = false;  ///< the model's frame is the input's with z negated (Oxford)
};

// ---- COLMAP cameras -> pinhole K + undistortion --------------------------------------------

struct Intrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  int model_id = 0;
  std::vector<double> dist;  ///< distortion coefficients (after f/cx/cy)
};

bool CameraIntrinsics(const io::ColmapCamera& cam, Intrinsics* out, std::string* why) {
  const std::vector<double>& p = cam.params;
  out->model_id = cam.model_id;
  out->K = Eigen::Matrix3d::Identity();
  switch (static_cast<io::CameraModelId>(cam.model_id)) {
    case io::CameraModelId::kSimplePinhole:
    case io::CameraModelId::kSimpleRadial:
    case io::CameraModelId::kRadial:
      out->K(0, 0) = out->K(1, 1) = p[0];
      out->K(0, 2) = p[1];
      out->K(1, 2) = p[2];
      out->dist.assign(p.begin() + 3, p.end());
      return true;
    case io::CameraModelId::kPinhole:
    case io::CameraModelId::kOpenCV:
      out->K(0, 0) = p[0];
      out->K(1, 1) = p[1];
      out->K(0, 2) = p[2];
      out->K(1, 2) = p[3];
      out->dist.assign(p.begin() + 4, p.end());
      return true;
    default:
      *why = "camera " + std::to_string(cam.camera_id) + ": model " +
             std::string(io::CameraModelName(cam.model_id).value_or("?")) +
             " is not supported (use SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL or OPENCV, "
             "or undistort the images first)";
      return false;
  }
}

/// Normalized distorted coordinates of normalized undistorted ones (COLMAP's models).
Eigen::Vector2d Distort(const Intrinsics& in, const Eigen::Vector2d& u) {
  const double r2 = u.squaredNorm();
  const std::vector<double>& d = in.dist;
  switch (static_cast<io::CameraModelId>(in.model_id)) {
    case io::CameraModelId::kSimpleRadial: return u * (1.0 + d[0] * r2);
    case io::CameraModelId::kRadial: return u * (1.0 + d[0] * r2 + d[1] * r2 * r2);
    case io::CameraModelId::kOpenCV: {
      const double radial = 1.0 + d[0] * r2 + d[1] * r2 * r2;
      const double x = u.x(), y = u.y();
      return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
              y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
    }
    default: return u;
  }
}

/// Pixel in the pinhole image with the same K: inverts Distort by fixed-point iteration.
Eigen::Vector2d Undistort(const Intrinsics& in, const Eigen::Vector2d& px) {
  if (in.dist.empty()) return px;
  const Eigen::Vector2d d((px.x() - in.K(0, 2)) / in.K(0, 0), (px.y() - in.K(1, 2)) / in.K(1, 1));
  Eigen::Vector2d u = d;
  for (int it = 0; it < 100; ++it) {
    const Eigen::Vector2d next = u + (d - Distort(in, u));
    if ((next - u).norm() < 1e-12) {
      u = next;
      break;
    }
    u = next;
  }
  return {in.K(0, 0) * u.x() + in.K(0, 2), in.K(1, 1) * u.y() + in.K(1, 2)};
}

// ---- Inputs ---------------------------------------------------------------------------------

std::uint64_t AddObservation(io::ColmapImage* image, const Eigen::Vector2d& xy, std::uint64_t pid) {
  io::ColmapPoint2D p;
  p.xy = xy;
  p.point3D_id = static_cast<std::int64_t>(pid);
  image->points2D.push_back(p);
  return image->points2D.size() - 1;
}

io::ColmapImage MakeImage(std::uint32_t id, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                          const std::string& name) {
  io::ColmapImage image;
  image.image_id = id;
  image.camera_id = id;
  const Eigen::Quaterniond q(R);
  image.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  image.tvec = t;
  image.name = name;
  return image;
}

io::ColmapCamera PinholeCamera(std::uint32_t id, const Eigen::Matrix3d& K, std::uint64_t w,
                               std::uint64_t h) {
  io::ColmapCamera cam;
  cam.camera_id = id;
  cam.model_id = static_cast<int>(io::CameraModelId::kPinhole);
  cam.width = w;
  cam.height = h;
  cam.params = {K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
  return cam;
}

bool LoadStrecha(const std::string& dir, Scene* scene, std::string* why) {
  const std::string tracks_path = (fs::path(dir) / "tracks.txt").string();
  std::ifstream in(tracks_path);
  if (!in) {
    *why = tracks_path + ": cannot open";
    return false;
  }
  io::ColmapModel& model = scene->model;
  std::string line;
  int line_no = 0;
  std::uint64_t next_id = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    io::ColmapPoint3D point;
    int n_obs = 0;
    const std::string where = tracks_path + ":" + std::to_string(line_no) + ": ";
    if (!(ss >> point.xyz.x() >> point.xyz.y() >> point.xyz.z() >> n_obs) || n_obs < 0 ||
        n_obs > 10000 || !point.xyz.allFinite()) {
      *why = where + "expected X Y Z n_obs";
      return false;
    }
    point.point3D_id = next_id++;
    for (int k = 0; k < n_obs; ++k) {
      int view = -1;
      Eigen::Vector2d xy;
      double err = 0.0;
      if (!(ss >> view >> xy.x() >> xy.y() >> err) || view < 0 || view > 100000 || !xy.allFinite()) {
        *why = where + "expected " + std::to_string(n_obs) + " groups of view x y err";
        return false;
      }
      const auto image_id = static_cast<std::uint32_t>(view + 1);
      if (!model.images.count(image_id)) {
        char name[32];
        std::snprintf(name, sizeof(name), "%04d.jpg", view);
        const auto cam = io::ReadStrechaCamera(
            (fs::path(dir) / "gt_dense_cameras" / (std::string(name) + ".camera")).string());
        if (!cam.ok()) {
          *why = cam.error();
          return false;
        }
        if (std::abs(cam->K(0, 1)) > 1e-9 || cam->distortion.norm() > 0.0) {
          *why = std::string(name) + ".camera: skew or distortion is not supported";
          return false;
        }
        model.cameras[image_id] = PinholeCamera(image_id, cam->K, cam->width, cam->height);
        model.images[image_id] = MakeImage(image_id, cam->RotationWorldToCamera(),
                                           cam->TranslationWorldToCamera(), name);
        scene->K[image_id] = cam->K;
      }
      io::ColmapTrackElement el;
      el.image_id = image_id;
      el.point2D_idx = static_cast<std::uint32_t>(
          AddObservation(&model.images[image_id], xy, point.point3D_id));
      point.track.push_back(el);
    }
    model.points3D[point.point3D_id] = point;
  }
  return true;
}

/// P = lambda K [R | t] with K upper triangular (positive diagonal, K22 = 1) and R a rotation.
bool DecomposeProjection(const Eigen::Matrix<double, 3, 4>& P, Eigen::Matrix3d* K,
                         Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  // RQ of M via QR of the row-reversed transpose.
  Eigen::Matrix3d flip = Eigen::Matrix3d::Zero();
  flip(0, 2) = flip(1, 1) = flip(2, 0) = 1.0;
  const Eigen::Matrix3d M = P.leftCols<3>();
  Eigen::HouseholderQR<Eigen::Matrix3d> qr((flip * M).transpose());
  const Eigen::Matrix3d Q0 = qr.householderQ();
  const Eigen::Matrix3d R0 = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d U = flip * R0.transpose() * flip;
  Eigen::Matrix3d Q = flip * Q0.transpose();
  const Eigen::Vector3d s = U.diagonal().cwiseSign();
  if (s.cwiseAbs().minCoeff() == 0.0) return false;
  U = U * s.asDiagonal();
  Q = s.asDiagonal() * Q;
  if (Q.determinant() < 0.0) return false;  // mirrored camera: not a rotation
  *K = U / U(2, 2);
  *R = Q;
  *t = U.inverse() * P.col(3);
  return K->allFinite() && t->allFinite();
}

bool LoadOxford(const std::string& dir, Scene* scene, std::string* why) {
  io::ColmapModel& model = scene->model;
  std::vector<std::vector<Eigen::Vector2d>> corners;
  for (int v = 0;; ++v) {
    char base[32];
    std::snprintf(base, sizeof(base), "house.%03d", v);
    std::ifstream pin((fs::path(dir) / "3D" / (std::string(base) + ".P")).string());
    if (!pin) break;
    Eigen::Matrix<double, 3, 4> P;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) pin >> P(r, c);
    Eigen::Matrix3d K, R;
    Eigen::Vector3d t;
    // The Model House frame is left-handed (det P[:, :3] < 0 with positive depths), which no
    // rotation can express: work in the mirrored frame (x, y, -z), the same for every view.
    const bool mirrored = pin && P.leftCols<3>().determinant() < 0.0;
    if (v == 0) scene->mirrored_z = mirrored;
    if (mirrored) P.col(2) *= -1.0;
    if (!pin || !P.allFinite() || mirrored != scene->mirrored_z ||
        !DecomposeProjection(P, &K, &R, &t)) {
      *why = std::string(base) + ".P: not a finite 3x4 camera matrix";
      return false;
    }
    const auto id = static_cast<std::uint32_t>(v + 1);
    model.cameras[id] = PinholeCamera(id, K, 768, 576);
    model.images[id] = MakeImage(id, R, t, std::string(base) + ".pgm");
    scene->K[id] = K;
    std::ifstream cin((fs::path(dir) / "2D" / (std::string(base) + ".corners")).string());
    std::vector<Eigen::Vector2d> list;
    Eigen::Vector2d xy;
    while (cin >> xy.x() >> xy.y()) list.push_back(xy);
    corners.push_back(std::move(list));
  }
  if (corners.empty()) {
    *why = dir + "/3D/house.000.P: cannot open";
    return false;
  }
  // Reference points (row i of house.p3d is track i), the starting xyz of each point.
  std::vector<Eigen::Vector3d> reference;
  std::ifstream p3d((fs::path(dir) / "3D" / "house.p3d").string());
  for (Eigen::Vector3d X; p3d >> X.x() >> X.y() >> X.z();) {
    reference.push_back(scene->mirrored_z ? Eigen::Vector3d(X.x(), X.y(), -X.z()) : X);
  }
  const std::string matches = (fs::path(dir) / "2D" / "house.nview-corners").string();
  std::ifstream in(matches);
  if (!in) {
    *why = matches + ": cannot open";
    return false;
  }
  std::string line;
  std::uint64_t id = 0;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ss(line);
    io::ColmapPoint3D point;
    point.point3D_id = ++id;
    std::string tok;
    for (int v = 0; ss >> tok; ++v) {
      if (tok == "*") continue;
      char* end = nullptr;
      const long idx = std::strtol(tok.c_str(), &end, 10);
      if (*end != '\0' || v >= static_cast<int>(corners.size()) || idx < 0 ||
          idx >= static_cast<long>(corners[v].size())) {
        *why = matches + ":" + std::to_string(line_no) + ": bad corner index \"" + tok + "\"";
        return false;
      }
      const auto image_id = static_cast<std::uint32_t>(v + 1);
      io::ColmapTrackElement el;
      el.image_id = image_id;
      el.point2D_idx = static_cast<std::uint32_t>(
          AddObservation(&model.images[image_id], corners[v][idx], point.point3D_id));
      point.track.push_back(el);
    }
    if (point.track.empty()) continue;
    if (point.point3D_id <= reference.size()) point.xyz = reference[point.point3D_id - 1];
    model.points3D[point.point3D_id] = point;
  }
  return true;
}

bool LoadColmap(const std::string& dir, Scene* scene, std::string* why) {
  auto model = io::ReadColmapModel(dir);
  if (!model.ok()) {
    *why = model.error();
    return false;
  }
  scene->binary_input = fs::exists(fs::path(dir) / "cameras.bin") &&
                        fs::exists(fs::path(dir) / "images.bin") &&
                        fs::exists(fs::path(dir) / "points3D.bin");
  scene->model = std::move(model.value());
  return true;
}

// ---- Tracks -> problems ---------------------------------------------------------------------

struct Job {
  std::uint64_t point3D_id = 0;
  tri::TriangulationProblem problem;
  std::vector<std::uint32_t> image_ids;  ///< per view
  std::string skip;                      ///< non-empty: not solved, this is why
  tri::TriangulationResult result;
};

bool BuildJobs(const Scene& scene, const Args& args, tri::Relaxation relaxation,
               std::vector<Job>* jobs, std::string* why) {
  std::map<std::uint32_t, Intrinsics> intrinsics;  // by camera_id
  for (const auto& [id, cam] : scene.model.cameras) {
    if (!CameraIntrinsics(cam, &intrinsics[id], why)) return false;
  }
  for (const auto& [pid, point] : scene.model.points3D) {
    if (args.max_tracks > 0 && static_cast<int>(jobs->size()) >= args.max_tracks) break;
    if (!args.tracks.empty() &&
        std::find(args.tracks.begin(), args.tracks.end(), pid) == args.tracks.end()) {
      continue;
    }
    Job job;
    job.point3D_id = pid;
    job.problem.relaxation = relaxation;
    for (const io::ColmapTrackElement& el : point.track) {
      const io::ColmapImage& image = scene.model.images.at(el.image_id);
      const Intrinsics& in = intrinsics.at(image.camera_id);
      tri::Camera cam;
      const auto k = scene.K.find(el.image_id);
      cam.K = k != scene.K.end() ? k->second : in.K;
      cam.R = io::RotationMatrix(image);
      cam.t = image.tvec;
      const Eigen::Vector2d xy = image.points2D.at(el.point2D_idx).xy;
      job.problem.cameras.push_back(cam);
      job.problem.observations.push_back(k != scene.K.end() ? xy : Undistort(in, xy));
      job.problem.threshold_px.push_back(args.threshold_px);
      job.image_ids.push_back(el.image_id);
    }
    std::string invalid;
    if (job.problem.size() < std::max(2, args.min_track_length)) {
      job.skip = "track has " + std::to_string(job.problem.size()) + " view(s), fewer than " +
                 std::to_string(std::max(2, args.min_track_length));
    } else if (!job.problem.Validate(&invalid)) {
      job.skip = "invalid problem: " + invalid;
    }
    jobs->push_back(std::move(job));
  }
  return true;
}

// ---- Solving with a pool, a progress bar ------------------------------------------------------

void ShowProgress(std::size_t done, std::size_t total, double elapsed_s) {
  constexpr int kWidth = 30;
  const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(frac * kWidth);
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu %3.0f%%  %.0f tracks/s  ETA %.0fs ",
               std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(), done,
               total, 100.0 * frac, rate, eta);
  std::fflush(stderr);
}

double SolveAll(std::vector<Job>* jobs, const tri::SolveOptions& options, int threads,
                bool progress) {
  std::atomic<std::size_t> next{0}, done{0};
  const auto start = Clock::now();
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs->size()) return;
      Job& job = (*jobs)[i];
      if (job.skip.empty()) job.result = tri::Triangulate(job.problem, options);
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  if (progress) {
    while (done.load() < jobs->size()) {
      ShowProgress(done.load(), jobs->size(),
                   std::chrono::duration<double>(Clock::now() - start).count());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  for (std::thread& t : pool) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (progress) {
    ShowProgress(jobs->size(), jobs->size(), elapsed);
    std::fprintf(stderr, "\n");
  }
  return elapsed;
}

// ---- Outputs --------------------------------------------------------------------------------

bool Solved(const Job& job) {
  return job.skip.empty() && job.result.status != "invalid_input" &&
         job.result.status != "numerical_error" && job.result.point.allFinite();
}

std::string StatusOf(const Job& job) { return job.skip.empty() ? job.result.status : "skipped"; }

std::vector<std::uint32_t> InlierImages(const Job& job) {
  std::vector<std::uint32_t> ids;
  if (!job.skip.empty()) return ids;
  for (int v : job.result.inliers) ids.push_back(job.image_ids[v]);
  std::sort(ids.begin(), ids.end());
  return ids;
}

void UpdateModel(const std::vector<Job>& jobs, io::ColmapModel* model) {
  for (const Job& job : jobs) {
    if (!Solved(job)) continue;
    io::ColmapPoint3D& point = model->points3D.at(job.point3D_id);
    point.xyz = job.result.point;
    double sum = 0.0;
    for (int v : job.result.inliers) sum += job.result.errors_px[v];
    point.error = job.result.inliers.empty() ? -1.0 : sum / static_cast<double>(job.result.inliers.size());
  }
}

nlohmann::json JobJson(const Job& job) {
  nlohmann::json j = {{"point3D_id", job.point3D_id}, {"status", StatusOf(job)},
                      {"certified", job.skip.empty() && job.result.certified},
                      {"num_views", job.problem.size()}};
  j["inlier_image_ids"] = InlierImages(job);
  if (job.skip.empty()) {
    j["cost"] = Number(job.result.cost);
    j["lower_bound"] = Number(job.result.lower_bound);
    j["gap"] = Number(job.result.gap);
    j["relaxation_used"] = tri::RelaxationName(job.result.relaxation_used);
    j["dual_certificate"] = job.result.dual_certificate;
    j["time_s"] = job.result.time_s;
    if (!job.result.message.empty()) j["message"] = job.result.message;
  } else {
    j["message"] = job.skip;
  }
  return j;
}

// One `certigeo solve` file per track that is solved (so a single track can be re-run alone).
bool ExportProblems(const std::vector<Job>& jobs, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return false;
  for (const Job& job : jobs) {
    if (!job.skip.empty()) continue;
    std::ofstream out(fs::path(dir) / ("point_" + std::to_string(job.point3D_id) + ".json"));
    out << tri::ProblemToJson(job.problem).dump() << "\n";
    if (!out) return false;
  }
  return true;
}

bool WriteReport(const std::vector<Job>& jobs, const std::string& path, bool jsonl) {
  std::ofstream out(path);
  out << std::setprecision(10);
  if (!jsonl) {
    out << "point3D_id,status,certified,num_views,num_inliers,inlier_image_ids,cost,lower_bound,"
           "gap,relaxation_used,time_s\n";
  }
  for (const Job& job : jobs) {
    if (jsonl) {
      out << JobJson(job).dump() << "\n";
      continue;
    }
    const std::vector<std::uint32_t> ids = InlierImages(job);
    std::string id_list;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (k) id_list += ';';
      id_list += std::to_string(ids[k]);  // += (not "lit" + string): GCC 12 -Wrestrict false positive
    }
    out << job.point3D_id << "," << StatusOf(job) << ","
        << ((job.skip.empty() && job.result.certified) ? "true" : "false") << ","
        << job.problem.size() << "," << ids.size() << "," << id_list << ",";
    if (job.skip.empty()) {
      out << job.result.cost << "," << job.result.lower_bound << "," << job.result.gap << ","
          << tri::RelaxationName(job.result.relaxation_used) << "," << job.result.time_s << "\n";
    } else {
      out << ",,,,\n";
    }
  }
  return static_cast<bool>(out);
}

nlohmann::json Summary(const std::vector<Job>& jobs, double elapsed_s, int threads) {
  int solved = 0, certified = 0, skipped = 0, failed = 0, dual = 0;
  std::map<std::string, int> by_relaxation;
  for (const Job& job : jobs) {
    if (!job.skip.empty()) {
      ++skipped;
    } else if (!Solved(job)) {
      ++failed;
    } else {
      ++solved;
      by_relaxation[tri::RelaxationName(job.result.relaxation_used)]++;
      if (job.result.certified) ++certified;
      if (job.result.certified && job.result.dual_certificate) ++dual;
    }
  }
  const int attempted = solved + failed;
  return {{"tracks", jobs.size()},
          {"solved", solved},
          {"certified", certified},
          {"certified_pct", attempted ? 100.0 * certified / attempted : 0.0},
          {"not_certified", attempted - certified},
          {"failed", failed},
          {"skipped", skipped},
          {"dual_certificate", dual},
          {"relaxation_used", by_relaxation},
          {"time_s", elapsed_s},
          {"tracks_per_s", elapsed_s > 0 ? attempted / elapsed_s : 0.0},
          {"threads", threads}};
}

int Run(const Args& args) {
  const int sources = !args.model_dir.empty() + !args.strecha_dir.empty() + !args.oxford_dir.empty();
  if (sources != 1) {
    std::cerr << kCmd << ": give exactly one of --model, --strecha, --oxford\n";
    return kExitBadInput;
  }
  tri::Relaxation relaxation;
  if (!tri::ParseRelaxation(args.relaxation, &relaxation)) {
    std::cerr << kCmd << ": --relaxation must be t, tf, rt, rtf or auto\n";
    return kExitBadInput;
  }
  if (!(args.threshold_px > 0.0) || !std::isfinite(args.threshold_px) || args.threads < 0 ||
      args.min_track_length < 0 || args.time_limit_s < 0.0 || args.max_tracks < 0) {
    std::cerr << kCmd << ": --threshold-px must be positive; --threads, --min-track-length, "
                         "--time-limit, --max-tracks non-negative\n";
    return kExitBadInput;
  }
  Scene scene;
  std::string why;
  const bool loaded = !args.model_dir.empty()     ? LoadColmap(args.model_dir, &scene, &why)
                      : !args.strecha_dir.empty() ? LoadStrecha(args.strecha_dir, &scene, &why)
                                                  : LoadOxford(args.oxford_dir, &scene, &why);
  if (loaded && args.model_dir.empty()) {  // the COLMAP reader validates on its own
    const io::Status valid = io::ValidateModel(scene.model, args.strecha_dir + args.oxford_dir);
    if (!valid.ok()) {
      std::cerr << kCmd << ": " << valid.error() << "\n";
      return kExitBadInput;
    }
  }
  std::vector<Job> jobs;
  if (!loaded || !BuildJobs(scene, args, relaxation, &jobs, &why)) {
    std::cerr << kCmd << ": " << why << "\n";
    return kExitBadInput;
  }

  if (!args.tracks.empty() && jobs.empty()) {
    std::cerr << kCmd << ": none of the --track ids is a point of the model\n";
    return kExitBadInput;
  }
  if (!args.export_problems_dir.empty() && !ExportProblems(jobs, args.export_problems_dir)) {
    std::cerr << kCmd << ": cannot write the problem files to " << args.export_problems_dir
              << "\n";
    return kExitBadInput;
  }

  tri::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  const int threads = args.threads > 0 ? args.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads > 1) options.sdp_threads = 1;  // the tracks already share the cores
  const bool progress = !args.quiet && !Quiet() && isatty(STDERR_FILENO);
  const double elapsed = SolveAll(&jobs, options, threads, progress);

  nlohmann::json summary = Summary(jobs, elapsed, threads);
  if (!args.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(args.out_dir, ec);
    io::ColmapModel out_model = scene.model;
    UpdateModel(jobs, &out_model);
    const bool binary = !args.text && (scene.binary_input || args.model_dir.empty());
    const io::Status written = io::WriteColmapModel(
        out_model, args.out_dir, binary ? io::ColmapFormat::kBinary : io::ColmapFormat::kText);
    const std::string report = (fs::path(args.out_dir) / (args.jsonl ? "report.jsonl" : "report.csv")).string();
    if (!written.ok() || !WriteReport(jobs, report, args.jsonl)) {
      std::cerr << kCmd << ": cannot write " << args.out_dir << ": "
                << (written.ok() ? report : written.error()) << "\n";
      return kExitBadInput;
    }
    summary["out"] = args.out_dir;
    summary["report"] = report;
    summary["format"] = binary ? "binary" : "text";
  }
  if (scene.mirrored_z) {
    summary["note"] = "the input frame is left-handed; points and poses are in its mirror (x, y, -z)";
  }
  if (args.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(1) << "tracks: " << summary["tracks"]
              << " (solved " << summary["solved"] << ", skipped " << summary["skipped"]
              << ", failed " << summary["failed"] << ")\n"
              << "certified: " << summary["certified"] << " ("
              << summary["certified_pct"].get<double>() << "%, " << summary["dual_certificate"]
              << " by dual certificate alone)\n"
              << "relaxations used: " << summary["relaxation_used"].dump() << "\n"
              << "time: " << std::setprecision(2) << elapsed << " s, " << std::setprecision(0)
              << summary["tracks_per_s"].get<double>() << " tracks/s on " << threads
              << " thread(s)\n";
    if (summary.contains("note")) std::cout << "note: " << summary["note"].get<std::string>() << "\n";
    if (summary.contains("out")) std::cout << "wrote " << args.out_dir << " and " << summary["report"].get<std::string>() << "\n";
  }
  return summary["not_certified"].get<int>() == 0 ? kExitCertified : kExitUncertified;
}

void RegisterTriangulateModelCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app->add_subcommand(
      "triangulate-model", "re-triangulate every track of a model with certified robust triangulation");
  cmd->add_option("--model", args->model_dir, "COLMAP model directory (text or binary)");
  cmd->add_option("--strecha", args->strecha_dir,
                  "instead of --model: Strecha folder (tracks.txt + gt_dense_cameras/)");
  cmd->add_option("--oxford", args->oxford_dir,
                  "instead of --model: VGG Oxford multi-view folder (2D/, 3D/ of the Model House)");
  cmd->add_option("--out", args->out_dir,
                  "write the model with the new points3D and report.csv here");
  cmd->add_option("--threads", args->threads, "worker threads (0 = all cores)");
  cmd->add_option("--threshold-px", args->threshold_px, "inlier threshold in pixels")
      ->capture_default_str();
  cmd->add_option("--relaxation", args->relaxation, "t, tf, rt, rtf or auto")->capture_default_str();
  cmd->add_option("--min-track-length", args->min_track_length,
                  "tracks with fewer views are reported and left as they are")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit_s, "per-track time limit in seconds (0 = none)");
  cmd->add_option("--max-tracks", args->max_tracks, "only the first N tracks (0 = all)");
  cmd->add_option("--track", args->tracks, "only the tracks with these point3D ids (repeatable)");
  cmd->add_option("--export-problems", args->export_problems_dir,
                  "also write every solved track as DIR/point_<id>.json (a `certigeo solve` "
                  "triangulation file)");
  cmd->add_flag("--text", args->text, "write the output model as text (default: as the input)");
  cmd->add_flag("--jsonl", args->jsonl, "write report.jsonl (one JSON object per point)");
  cmd->add_flag("--json", args->json, "print the summary as JSON");
  cmd->add_flag("--quiet", args->quiet, "no progress bar");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredTriangulateModel =
    RegisterTopCommand("triangulate-model", &RegisterTriangulateModelCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_triangulate_model
