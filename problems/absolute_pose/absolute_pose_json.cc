#include "problems/absolute_pose/absolute_pose_json.h"

#include <cmath>

#include "problems/common/consensus_json.h"

namespace certigeo::absolute_pose {

namespace {

bool IsNumberArray(const nlohmann::json& v, size_t n) {
  if (!v.is_array() || v.size() != n) return false;
  for (const auto& x : v) {
    if (!x.is_number()) return false;
  }
  return true;
}

template <int D>
bool ReadVectors(const nlohmann::json& j, const char* key, const char* shape,
                 std::vector<Eigen::Matrix<double, D, 1>>* out, std::string* why) {
  if (!j.contains(key) || !j[key].is_array()) {
    *why = std::string("\"") + key + "\" must be an array of " + shape;
    return false;
  }
  out->clear();
  for (size_t i = 0; i < j[key].size(); ++i) {
    const auto& p = j[key][i];
    if (!IsNumberArray(p, D)) {
      *why = std::string("\"") + key + "\"[" + std::to_string(i) + "] must be " + shape + " numbers";
      return false;
    }
    Eigen::Matrix<double, D, 1> v;
    for (int d = 0; d < D; ++d) v[d] = p[d].get<double>();
    out->push_back(v);
  }
  return true;
}

bool ReadMatrix3(const nlohmann::json& j, const char* key, Eigen::Matrix3d* M, std::string* why) {
  const auto& v = j[key];
  if (!v.is_array() || v.size() != 3) {
    *why = std::string("\"") + key + "\" must be a 3x3 array of rows";
    return false;
  }
  for (int r = 0; r < 3; ++r) {
    if (!IsNumberArray(v[r], 3)) {
      *why = std::string("\"") + key + "\"[" + std::to_string(r) + "] must be a row of 3 numbers";
      return false;
    }
    for (int c = 0; c < 3; ++c) (*M)(r, c) = v[r][c].get<double>();
  }
  return true;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Rows(const Eigen::Matrix3d& M) {
  nlohmann::json o = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) o.push_back({M(r, 0), M(r, 1), M(r, 2)});
  return o;
}

}  // namespace

bool ParseAbsolutePoseJson(const nlohmann::json& j, AbsolutePoseData* data, std::string* why) {
  if (!j.is_object()) {
    *why = "the problem must be a JSON object";
    return false;
  }
  if (!ReadVectors<3>(j, "points", "[X, Y, Z]", &data->points, why) ||
      !ReadVectors<2>(j, "pixels", "[u, v]", &data->pixels, why)) {
    return false;
  }
  if (!j.contains("K")) {
    *why = "\"K\" (3x3 intrinsics) is required";
    return false;
  }
  if (!ReadMatrix3(j, "K", &data->K, why)) return false;
  if (!j.contains("epsilon") || !j["epsilon"].is_number()) {
    *why = "\"epsilon\" (a number, pixels) is required";
    return false;
  }
  data->epsilon = j["epsilon"].get<double>();
  if (j.contains("prior_R")) {
    Eigen::Matrix3d R0;
    if (!ReadMatrix3(j, "prior_R", &R0, why)) return false;
    data->prior_R = R0;
  }
  if (j.contains("max_rotation_deg")) {
    if (!j["max_rotation_deg"].is_number()) {
      *why = "\"max_rotation_deg\" must be a number";
      return false;
    }
    if (!data->prior_R) {
      *why = "\"max_rotation_deg\" needs \"prior_R\"";
      return false;
    }
    data->max_rotation_deg = j["max_rotation_deg"].get<double>();
  }
  if (j.contains("camera_center_box")) {
    const auto& b = j["camera_center_box"];
    if (!b.is_array() || b.size() != 2 || !IsNumberArray(b[0], 3) || !IsNumberArray(b[1], 3)) {
      *why = "\"camera_center_box\" must be [[xmin, ymin, zmin], [xmax, ymax, zmax]]";
      return false;
    }
    data->camera_center_box = std::make_pair(
        Eigen::Vector3d(b[0][0].get<double>(), b[0][1].get<double>(), b[0][2].get<double>()),
        Eigen::Vector3d(b[1][0].get<double>(), b[1][1].get<double>(), b[1][2].get<double>()));
  }
  return data->Validate(why);
}

nlohmann::json ProblemToJson(const AbsolutePoseData& data) {
  nlohmann::json j;
  j["kind"] = "absolute_pose";
  j["points"] = nlohmann::json::array();
  for (const auto& p : data.points) j["points"].push_back({p[0], p[1], p[2]});
  j["pixels"] = nlohmann::json::array();
  for (const auto& x : data.pixels) j["pixels"].push_back({x[0], x[1]});
  j["K"] = Rows(data.K);
  j["epsilon"] = data.epsilon;
  if (data.prior_R) {
    j["prior_R"] = Rows(*data.prior_R);
    j["max_rotation_deg"] = data.max_rotation_deg;
  }
  if (data.camera_center_box) {
    const auto& [lo, hi] = *data.camera_center_box;
    j["camera_center_box"] = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
  }
  return j;
}

nlohmann::json ResultToJson(const AbsolutePoseData& data, const SolveResult& r) {
  nlohmann::json j = problems::ConsensusResultJson("absolute_pose", r.status, r.num_inliers, r.inliers,
                                                   r.upper_bound, data.size(), r.nodes, r.time_s);
  j["model"] = {{"R", Rows(r.model.R)}, {"t", {r.model.t[0], r.model.t[1], r.model.t[2]}}};
  nlohmann::json err = nlohmann::json::array();
  for (double v : r.errors_px) err.push_back(Number(v));
  j["errors_px"] = err;
  j["epsilon"] = data.epsilon;
  j["ransac_inliers"] = r.ransac_inliers;
  j["sdp_solves"] = r.sdp_solves;
  j["sdp_failures"] = r.sdp_failures;
  j["pose_space_boxes"] = r.pose_space_boxes;
  j["conflict_edges"] = r.conflict_edges;
  j["preprocess_fixings"] = r.preprocess_fixings;
  nlohmann::json dom;
  dom["shape"] = "ball";
  dom["center"] = {r.domain.center[0], r.domain.center[1], r.domain.center[2]};
  dom["radius"] = r.domain.radius;
  dom["source"] = data.camera_center_box ? "camera_center_box (circumscribed ball)"
                                         : "default (2 half-diagonals of the points' bounding box, "
                                           "enlarged to 1.5x the RANSAC camera centre's distance)";
  dom["optimum_on_boundary"] = r.on_domain_boundary;
  j["domain"] = dom;
  j["message"] = r.message;
  return j;
}

}  // namespace certigeo::absolute_pose
