#include "problems/relative_pose/relative_pose_json.h"

#include <cmath>

#include "problems/common/consensus_json.h"

namespace certigeo::relative_pose {

namespace {

bool ReadPixels(const nlohmann::json& j, const char* key, std::vector<Eigen::Vector2d>* out,
                std::string* why) {
  if (!j.contains(key) || !j[key].is_array()) {
    *why = std::string("\"") + key + "\" must be an array of [u, v]";
    return false;
  }
  out->clear();
  for (size_t i = 0; i < j[key].size(); ++i) {
    const auto& p = j[key][i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      *why = std::string("\"") + key + "\"[" + std::to_string(i) + "] must be [u, v] numbers";
      return false;
    }
    out->emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return true;
}

bool ReadMatrix(const nlohmann::json& j, const char* key, Eigen::Matrix3d* out, std::string* why) {
  const std::string msg = std::string("\"") + key + "\" must be a 3x3 array of numbers";
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
    *why = msg;
    return false;
  }
  for (int r = 0; r < 3; ++r) {
    const auto& row = j[key][r];
    if (!row.is_array() || row.size() != 3) {
      *why = msg;
      return false;
    }
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) {
        *why = msg;
        return false;
      }
      (*out)(r, c) = row[c].get<double>();
    }
  }
  return true;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Matrix(const Eigen::Matrix3d& M) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) a.push_back({Number(M(r, 0)), Number(M(r, 1)), Number(M(r, 2))});
  return a;
}

nlohmann::json Array(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(Number(x));
  return a;
}

}  // namespace

bool ParseRelativePoseJson(const nlohmann::json& j, RelativePoseData* data, std::string* why) {
  if (!j.is_object()) {
    *why = "the problem must be a JSON object";
    return false;
  }
  if (!ReadPixels(j, "pixels1", &data->pixels1, why) ||
      !ReadPixels(j, "pixels2", &data->pixels2, why) || !ReadMatrix(j, "K1", &data->K1, why) ||
      !ReadMatrix(j, "K2", &data->K2, why)) {
    return false;
  }
  if (!j.contains("epsilon") || !j["epsilon"].is_number()) {
    *why = "\"epsilon\" (a number) is required";
    return false;
  }
  data->epsilon = j["epsilon"].get<double>();
  return data->Validate(why);
}

nlohmann::json ProblemToJson(const RelativePoseData& data) {
  nlohmann::json j;
  j["kind"] = "relative_pose";
  for (const auto* key : {"pixels1", "pixels2"}) j[key] = nlohmann::json::array();
  for (int i = 0; i < data.size(); ++i) {
    j["pixels1"].push_back({data.pixels1[i].x(), data.pixels1[i].y()});
    j["pixels2"].push_back({data.pixels2[i].x(), data.pixels2[i].y()});
  }
  j["K1"] = Matrix(data.K1);
  j["K2"] = Matrix(data.K2);
  j["epsilon"] = data.epsilon;
  return j;
}

nlohmann::json ResultToJson(const RelativePoseData& data, const SolveResult& r) {
  nlohmann::json j = problems::ConsensusResultJson("relative_pose", r.status, r.num_inliers, r.inliers,
                                                   r.upper_bound, data.size(), r.nodes, r.time_s);
  j["model"] = {{"R", Matrix(r.model.R)},
                {"t", {Number(r.model.t[0]), Number(r.model.t[1]), Number(r.model.t[2])}},
                {"E", Matrix(r.model.E)}};
  j["algebraic_errors"] = Array(r.algebraic_errors);
  j["sampson_errors_px"] = Array(r.sampson_errors_px);
  j["epsilon"] = data.epsilon;
  j["ransac_inliers"] = r.ransac_inliers;
  j["sdp_solves"] = r.sdp_solves;
  j["sdp_failures"] = r.sdp_failures;
  j["message"] = r.message;
  return j;
}

}  // namespace certigeo::relative_pose
