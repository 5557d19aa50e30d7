// `certigeo register-gps --model DIR --gps FILE.csv`: certified registration of an SfM model
// (COLMAP) to GPS.  GPS goes to a local ENU frame (GeographicLib LocalCartesian at the first
// fix); camera centres are registered to it by the similarity module; the result (transform,
// inliers, certificate, residual per image) is written as JSON, and with --out the model is
// written back transformed into the ENU frame.  A top view (East-North) of the registered camera
// centres against the GPS fixes goes to --out/topview.svg (or --plot FILE); its path is the
// "topview_svg" field of the JSON (stdout stays pure JSON).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/colmap_io.h"
#include "io/enu.h"
#include "io/gps.h"
#include "problems/similarity/similarity_json.h"
#include "problems/similarity/solve_similarity.h"
#include "tools/commands.h"
#include "tools/svg_plot.h"

namespace certigeo::cli::cmd_register_gps {

namespace {

namespace fs = std::filesystem;

struct RegisterArgs {
  std::string model_dir;
  std::string gps_file;
  std::string out_dir;
  std::string plot;  // top-view SVG; default <out_dir>/topview.svg
  double epsilon = 5.0;
  double scale_min = 1e-4, scale_max = 1e4;
  double time_limit_s = 0.0;
  int threads = 0;
  bool text = false;
};

/// East-North view: registered camera centres (inliers and outliers apart), GPS fixes, and the
/// residual from each centre to its fix.  Equal aspect, so distances read true in metres.
PlotSpec TopView(const similarity::SimilarityData& data, const similarity::SolveResult& result,
                 const std::vector<bool>& is_inlier) {
  PlotSpec spec;
  char title[160];
  std::snprintf(title, sizeof(title), "register-gps top view: %d/%d inliers (epsilon %g m), %s",
                result.num_inliers, data.size(), data.epsilon, result.status.c_str());
  spec.title = title;
  spec.x_label = "East (m, ENU at the first fix)";
  spec.y_label = "North (m)";
  spec.equal_aspect = true;
  PlotSegments in_res, out_res;
  in_res.label = "residual (inlier)";
  in_res.colour = "#2ca02c";
  out_res.label = "residual (outlier)";
  out_res.colour = "#d62728";
  out_res.dashed = true;
  PlotSeries gps, cam_in, cam_out;
  gps.label = "GPS fix";
  gps.line = false;
  gps.marker = Marker::Square;
  gps.filled = false;
  gps.colour = "#333333";
  cam_in.label = "camera centre, inlier";
  cam_in.line = false;
  cam_in.colour = "#2ca02c";
  cam_out.label = "camera centre, outlier";
  cam_out.line = false;
  cam_out.marker = Marker::Cross;
  cam_out.colour = "#d62728";
  for (int i = 0; i < data.size(); ++i) {
    const Eigen::Vector3d c = result.model.Apply(data.source[i]);
    const Eigen::Vector3d& g = data.target[i];
    const bool in = is_inlier[static_cast<std::size_t>(i)];
    PlotSegments& seg = in ? in_res : out_res;
    seg.x0.push_back(c.x());
    seg.y0.push_back(c.y());
    seg.x1.push_back(g.x());
    seg.y1.push_back(g.y());
    gps.x.push_back(g.x());
    gps.y.push_back(g.y());
    PlotSeries& cam = in ? cam_in : cam_out;
    cam.x.push_back(c.x());
    cam.y.push_back(c.y());
  }
  spec.segments = {in_res, out_res};
  spec.series = {gps, cam_in, cam_out};
  return spec;
}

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
  std::string plot_path = args.plot;
  if (plot_path.empty() && !args.out_dir.empty())
    plot_path = (fs::path(args.out_dir) / "topview.svg").string();
  if (!plot_path.empty()) out["topview_svg"] = plot_path;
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
  if (!plot_path.empty()) {
    std::string plot_error;
    if (!WriteLinePlotSvg(TopView(data, result, is_inlier), plot_path, &plot_error)) {
      std::cerr << "certigeo register-gps: " << plot_error << "\n";
      return kExitBadInput;
    }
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
  cmd->add_option("--plot", args->plot,
                  "top-view SVG (East-North: camera centres, GPS fixes, inliers, outliers); "
                  "default <--out>/topview.svg");
  cmd->add_flag("--text", args->text, "write the output model as text (default binary)");
  cmd->add_option("--time-limit", args->time_limit_s, "time limit in seconds (0 = none)");
  cmd->add_option("--threads", args->threads, "worker threads (0 = all cores)");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredRegisterGps = RegisterTopCommand("register-gps", &RegisterRegisterGpsCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_register_gps
