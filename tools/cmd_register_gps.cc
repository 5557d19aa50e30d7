// `certigeo register-gps --model DIR --gps FILE.csv`: certified registration of an SfM model
// (COLMAP) to GPS.  GPS goes to a local ENU frame (GeographicLib LocalCartesian at the first
// fix); camera centres are registered to it by the similarity module; the result (transform,
// inliers, certificate, residual per image) is written as JSON, and with --out the model is
// written back transformed into the ENU frame.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "io/colmap_io.h"
#include "io/enu.h"
#include "io/gps.h"
#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"
#include "tools/commands.h"

namespace certigeo::cli {

namespace {

namespace fs = std::filesystem;

struct RegisterArgs {
  std::string model_dir;
  std::string gps_file;
  std::string out_dir;
  double epsilon = 5.0;
  double scale_min = 1e-4, scale_max = 1e4;
  double time_limit_s = 0.0;
  int threads = 0;
  bool text = false;
};

int Run(const RegisterArgs& args) {
  auto model = io::ReadColmapModel(args.model_dir);
  if (!model.ok()) {
    std::cerr << "certigeo register-gps: " << model.error() << "\n";
    return kExitBadInput;
  }
  auto gps = io::ReadGpsCsv(args.gps_file);
  if (!gps.ok()) {
    std::cerr << "certigeo register-gps: " << gps.error() << "\n";
    return kExitBadInput;
  }
  std::map<std::string, const io::ColmapImage*> by_name;
  for (const auto& [id, image] : model->images) by_name[image.name] = &image;
  for (const auto& rec : gps.value()) {
    if (!by_name.count(rec.name)) {
      std::cerr << "certigeo register-gps: " << args.gps_file << ": image \"" << rec.name
                << "\" is not in the model " << args.model_dir << "\n";
      return kExitBadInput;
    }
  }
  auto enu = io::GpsToEnu(gps.value());
  if (!enu.ok()) {
    std::cerr << "certigeo register-gps: " << enu.error() << "\n";
    return kExitBadInput;
  }
  similarity::SimilarityData data;
  data.epsilon = args.epsilon;
  data.scale_min = args.scale_min;
  data.scale_max = args.scale_max;
  std::vector<std::string> names;
  for (size_t i = 0; i < gps->size(); ++i) {
    const auto& rec = gps.value()[i];
    names.push_back(rec.name);
    data.source.push_back(io::CameraCenter(*by_name.at(rec.name)));
    data.target.push_back(enu->enu[i]);
  }
  std::string why;
  if (!data.Validate(&why)) {
    std::cerr << "certigeo register-gps: " << why << "\n";
    return kExitBadInput;
  }
  similarity::SolveOptions options;
  options.time_limit_s = args.time_limit_s;
  options.num_threads = args.threads;
  const similarity::SolveResult result = similarity::SolveSimilarity(data, options);
  nlohmann::json out = similarity::ResultToJson(data, result);
  out["kind"] = "register_gps";
  out["enu_origin"] = {{"latitude", enu->origin.latitude},
                       {"longitude", enu->origin.longitude},
                       {"altitude", enu->origin.altitude}};
  nlohmann::json per_image = nlohmann::json::array();
  std::vector<bool> is_inlier(names.size(), false);
  for (int i : result.inliers) is_inlier[i] = true;
  for (size_t i = 0; i < names.size(); ++i) {
    per_image.push_back({{"image", names[i]},
                         {"residual_m", result.residuals[i]},
                         {"inlier", static_cast<bool>(is_inlier[i])}});
  }
  out["images"] = per_image;
  out["inlier_images"] = nlohmann::json::array();
  for (int i : result.inliers) out["inlier_images"].push_back(names[i]);
  if (!args.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(args.out_dir, ec);
    io::ColmapModel transformed = model.value();
    const auto status =
        io::ApplySimilarity(&transformed, result.model.scale, result.model.R, result.model.t);
    const auto written = status.ok()
                             ? io::WriteColmapModel(transformed, args.out_dir,
                                                    args.text ? io::ColmapFormat::kText
                                                              : io::ColmapFormat::kBinary)
                             : status;
    if (!written.ok()) {
      std::cerr << "certigeo register-gps: cannot write " << args.out_dir << ": "
                << written.error() << "\n";
      return kExitBadInput;
    }
    std::ofstream((fs::path(args.out_dir) / "registration.json").string()) << out.dump(2) << "\n";
  }
  std::cout << out.dump(2) << "\n";
  return result.status == "optimal" ? kExitCertified : kExitUncertified;
}

void RegisterRegisterGpsCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<RegisterArgs>();
  CLI::App* cmd = app->add_subcommand(
      "register-gps", "Certified registration of a COLMAP model to GPS (image_name,lat,lon,alt)");
  cmd->add_option("--model", args->model_dir, "COLMAP model directory (text or binary)")->required();
  cmd->add_option("--gps", args->gps_file, "CSV: image_name, latitude, longitude, altitude")
      ->required();
  cmd->add_option("--epsilon", args->epsilon, "inlier threshold in metres")->capture_default_str();
  cmd->add_option("--scale-min", args->scale_min, "smallest admissible scale (metres per model unit)")
      ->capture_default_str();
  cmd->add_option("--scale-max", args->scale_max, "largest admissible scale")->capture_default_str();
  cmd->add_option("--out", args->out_dir,
                  "write the model transformed into the ENU frame and registration.json here");
  cmd->add_flag("--text", args->text, "write the output model as text (default binary)");
  cmd->add_option("--time-limit", args->time_limit_s, "time limit in seconds (0 = none)");
  cmd->add_option("--threads", args->threads, "worker threads (0 = all cores)");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegistered = RegisterTopCommand("register-gps", &RegisterRegisterGpsCommand);

}  // namespace

}  // namespace certigeo::cli
