#include "bench/compare_strecha.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "io/strecha.h"

namespace certigeo::bench {

namespace {

namespace fs = std::filesystem;

std::string SceneName(const std::string& scene_dir) {
  std::string name = fs::path(scene_dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(scene_dir).lexically_normal().parent_path().filename().string();
  if (name.rfind("strecha_", 0) == 0) name = name.substr(8);
  return name;
}

std::vector<std::string> SortedFiles(const fs::path& dir, const std::string& prefix,
                                     const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() >= prefix.size() + suffix.size() && f.rfind(prefix, 0) == 0 &&
        f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Reads the non-comment rows of a whitespace table; each row must have `cols` finite values.
io::Result<std::vector<std::vector<double>>> ReadRows(const std::string& path, std::size_t cols,
                                                      std::vector<std::string>* comments) {
  std::ifstream in(path);
  if (!in) return io::Status::Error(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    if (line[b] == '#') {
      if (comments) comments->push_back(line.substr(b + 1));
      continue;
    }
    std::istringstream ss(line);
    std::vector<double> v;
    double x = 0.0;
    while (ss >> x) v.push_back(x);
    if (!ss.eof() || v.size() != cols ||
        !std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); }))
      return io::Status::Error(path + ":" + std::to_string(lineno) + ": expected " +
                               std::to_string(cols) + " finite numbers");
    rows.push_back(std::move(v));
  }
  return rows;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0.0) {
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = -1.0;
    R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  return R;
}

/// Picks n_in labelled inliers and up to n - n_in labelled outliers (order shuffled); returns
/// the picked indices and how many outlier slots remain to fill synthetically.
io::Result<std::pair<std::vector<int>, int>> Pick(const std::vector<bool>& labels, int n,
                                                  double outlier_ratio, std::mt19937_64& rng,
                                                  const std::string& label) {
  if (n < 1) return io::Status::Error("subsample size must be >= 1");
  std::vector<int> in, out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    (labels[i] ? in : out).push_back(static_cast<int>(i));
  const int n_in = static_cast<int>(std::lround(n * (1.0 - outlier_ratio)));
  if (static_cast<int>(in.size()) < n_in)
    return io::Status::Error(label + ": only " + std::to_string(in.size()) +
                             " labelled inliers, need " + std::to_string(n_in));
  std::shuffle(in.begin(), in.end(), rng);
  std::shuffle(out.begin(), out.end(), rng);
  std::vector<int> pick(in.begin(), in.begin() + n_in);
  const int n_out = n - n_in;
  const int real_out = std::min(n_out, static_cast<int>(out.size()));
  pick.insert(pick.end(), out.begin(), out.begin() + real_out);
  std::shuffle(pick.begin(), pick.end(), rng);
  return std::make_pair(pick, n_out - real_out);
}

}  // namespace

io::Result<std::vector<std::string>> FindStrechaScenes(const std::string& dir) {
  auto is_scene = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(p / "abs_pose", ec) || fs::is_directory(p / "pairs", ec);
  };
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return io::Status::Error(dir + ": not a directory");
  if (is_scene(dir)) return std::vector<std::string>{dir};
  std::vector<std::string> scenes;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("strecha_", 0) == 0 && is_scene(e.path())) scenes.push_back(e.path().string());
  }
  std::sort(scenes.begin(), scenes.end());
  if (scenes.empty())
    return io::Status::Error(dir + ": no Strecha scene (a folder with abs_pose/ or pairs/)");
  return scenes;
}

io::Result<std::vector<StrechaAbsoluteCase>> ReadStrechaAbsolute(const std::string& scene_dir,
                                                                 double epsilon_px) {
  std::vector<StrechaAbsoluteCase> cases;
  const fs::path scene(scene_dir);
  for (const std::string& file : SortedFiles(scene / "abs_pose", "query_", ".txt")) {
    std::vector<std::string> comments;
    auto rows = ReadRows(file, 7, &comments);
    if (!rows) return rows.status();
    const std::string stem = fs::path(file).stem().string();  // query_NNNN
    const std::string view = stem.substr(6);
    auto cam = io::ReadStrechaCamera((scene / "gt_dense_cameras" / (view + ".jpg.camera")).string());
    if (!cam) return cam.status();
    StrechaAbsoluteCase c;
    c.label = SceneName(scene_dir) + " view " + view;
    c.data.K = cam->K;
    for (const std::string& com : comments) {  // the file's own K, if given, wins
      std::istringstream ss(com);
      std::string tag;
      ss >> tag;
      if (tag != "K") continue;
      Eigen::Matrix3d K;
      for (int k = 0; k < 9; ++k) ss >> K(k / 3, k % 3);
      if (ss && K.allFinite()) c.data.K = K;
    }
    c.data.epsilon = epsilon_px;
    for (const auto& r : *rows) {
      c.data.points.emplace_back(r[0], r[1], r[2]);
      c.data.pixels.emplace_back(r[3], r[4]);
      c.labelled_inlier.push_back(r[6] > 0.5);
    }
    c.truth.R = cam->RotationWorldToCamera();
    c.truth.t = cam->TranslationWorldToCamera();
    cases.push_back(std::move(c));
  }
  if (cases.empty()) return io::Status::Error(scene_dir + ": no abs_pose/query_*.txt");
  return cases;
}

io::Result<std::vector<StrechaRelativeCase>> ReadStrechaRelative(const std::string& scene_dir,
                                                                 double epsilon) {
  std::vector<StrechaRelativeCase> cases;
  const fs::path scene(scene_dir);
  for (const std::string& file : SortedFiles(scene / "pairs", "", "_matches.txt")) {
    const std::string base = fs::path(file).filename().string();
    const std::string pair = base.substr(0, base.size() - std::string("_matches.txt").size());
    auto rows = ReadRows(file, 6, nullptr);
    if (!rows) return rows.status();
    const std::string gt_path = (scene / "pairs" / (pair + "_gt.txt")).string();
    auto gt = ReadRows(gt_path, 3, nullptr);
    if (!gt) return gt.status();
    if (gt->size() < 13) return io::Status::Error(gt_path + ": expected K_i, K_j, R, t rows");
    auto mat = [&](std::size_t r0) {
      Eigen::Matrix3d M;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) M(r, k) = (*gt)[r0 + static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
      return M;
    };
    StrechaRelativeCase c;
    c.label = SceneName(scene_dir) + " pair " + pair;
    c.data.K1 = mat(0);
    c.data.K2 = mat(3);
    c.data.epsilon = epsilon;
    c.truth.R = NearestRotation(mat(6));
    const Eigen::Vector3d t((*gt)[9][0], (*gt)[9][1], (*gt)[9][2]);
    if (!(t.norm() > 0.0)) return io::Status::Error(gt_path + ": zero translation");
    c.truth.t = t.normalized();
    Eigen::Matrix3d tx;
    tx << 0.0, -c.truth.t.z(), c.truth.t.y(), c.truth.t.z(), 0.0, -c.truth.t.x(), -c.truth.t.y(),
        c.truth.t.x(), 0.0;
    c.truth.E = tx * c.truth.R;
    for (const auto& r : *rows) {
      c.data.pixels1.emplace_back(r[0], r[1]);
      c.data.pixels2.emplace_back(r[2], r[3]);
      c.labelled_inlier.push_back(r[5] > 0.5);
    }
    cases.push_back(std::move(c));
  }
  if (cases.empty()) return io::Status::Error(scene_dir + ": no pairs/*_matches.txt");
  return cases;
}

io::Result<StrechaAbsoluteCase> SubsampleAbsolute(const StrechaAbsoluteCase& full, int n,
                                                  double outlier_ratio, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto picked = Pick(full.labelled_inlier, n, outlier_ratio, rng, full.label);
  if (!picked) return picked.status();
  StrechaAbsoluteCase c;
  c.data = full.data;
  c.data.points.clear();
  c.data.pixels.clear();
  c.truth = full.truth;
  for (int i : picked->first) {
    c.data.points.push_back(full.data.points[static_cast<std::size_t>(i)]);
    c.data.pixels.push_back(full.data.pixels[static_cast<std::size_t>(i)]);
    c.labelled_inlier.push_back(full.labelled_inlier[static_cast<std::size_t>(i)]);
  }
  // Synthetic outliers: real 3-D points with a uniform pixel in the image (2 cx x 2 cy).
  std::uniform_real_distribution<double> u(0.0, 2.0 * full.data.K(0, 2));
  std::uniform_real_distribution<double> v(0.0, 2.0 * full.data.K(1, 2));
  std::uniform_int_distribution<std::size_t> any(0, full.data.points.size() - 1);
  for (int k = 0; k < picked->second; ++k) {
    c.data.points.push_back(full.data.points[any(rng)]);
    c.data.pixels.emplace_back(u(rng), v(rng));
    c.labelled_inlier.push_back(false);
  }
  c.synthetic_outliers = picked->second;
  c.label = full.label + " (n=" + std::to_string(n) + ")";
  return c;
}

io::Result<StrechaRelativeCase> SubsampleRelative(const StrechaRelativeCase& full, int n,
                                                  double outlier_ratio, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto picked = Pick(full.labelled_inlier, n, outlier_ratio, rng, full.label);
  if (!picked) return picked.status();
  StrechaRelativeCase c;
  c.data = full.data;
  c.data.pixels1.clear();
  c.data.pixels2.clear();
  c.truth = full.truth;
  for (int i : picked->first) {
    c.data.pixels1.push_back(full.data.pixels1[static_cast<std::size_t>(i)]);
    c.data.pixels2.push_back(full.data.pixels2[static_cast<std::size_t>(i)]);
    c.labelled_inlier.push_back(full.labelled_inlier[static_cast<std::size_t>(i)]);
  }
  std::uniform_real_distribution<double> u(0.0, 2.0 * full.data.K2(0, 2));
  std::uniform_real_distribution<double> v(0.0, 2.0 * full.data.K2(1, 2));
  std::uniform_int_distribution<std::size_t> any(0, full.data.pixels1.size() - 1);
  for (int k = 0; k < picked->second; ++k) {
    c.data.pixels1.push_back(full.data.pixels1[any(rng)]);
    c.data.pixels2.emplace_back(u(rng), v(rng));
    c.labelled_inlier.push_back(false);
  }
  c.synthetic_outliers = picked->second;
  c.label = full.label + " (n=" + std::to_string(n) + ")";
  return c;
}

}  // namespace certigeo::bench
