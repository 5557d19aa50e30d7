#include "problems/similarity/similarity_json.h"

#include <cmath>

#include "problems/common/consensus_json.h"

namespace certigeo::similarity {

namespace {

bool ReadPoints(const nlohmann::json& j, const char* key, Points* out, std::string* why) {
  if (!j.contains(key) || !j[key].is_array()) {
    *why = std::string("\"") + key + "\" must be an array of [x, y, z]";
    return false;
  }
  out->clear();
  for (size_t i = 0; i < j[key].size(); ++i) {
    const auto& p = j[key][i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number()) {
      *why = std::string("\"") + key + "\"[" + std::to_string(i) + "] must be [x, y, z] numbers";
      return false;
    }
    out->emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return true;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

bool ParseSimilarityJson(const nlohmann::json& j, SimilarityData* data, std::string* why) {
  if (!j.is_object()) {
    *why = "the problem must be a JSON object";
    return false;
  }
  if (!ReadPoints(j, "source", &data->source, why) || !ReadPoints(j, "target", &data->target, why)) {
    return false;
  }
  if (!j.contains("epsilon") || !j["epsilon"].is_number()) {
    *why = "\"epsilon\" (a number) is required";
    return false;
  }
  data->epsilon = j["epsilon"].get<double>();
  if (j.contains("scale_range")) {
    const auto& r = j["scale_range"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number()) {
      *why = "\"scale_range\" must be [min, max]";
      return false;
    }
    data->scale_min = r[0].get<double>();
    data->scale_max = r[1].get<double>();
  }
  return data->Validate(why);
}

nlohmann::json ResultToJson(const SimilarityData& data, const SolveResult& r) {
  nlohmann::json j = problems::ConsensusResultJson("similarity", r.status, r.num_inliers, r.inliers,
                                                   r.upper_bound, data.size(), r.nodes, r.time_s);
  auto model = [](const SimilarityModel& m) {
    nlohmann::json o;
    o["scale"] = m.scale;
    o["R"] = nlohmann::json::array();
    for (int row = 0; row < 3; ++row) o["R"].push_back({m.R(row, 0), m.R(row, 1), m.R(row, 2)});
    o["t"] = {m.t[0], m.t[1], m.t[2]};
    return o;
  };
  j["model"] = model(r.model);
  j["certified_model"] = model(r.certified_model);
  nlohmann::json res = nlohmann::json::array();
  for (double v : r.residuals) res.push_back(Number(v));
  j["residuals"] = res;
  j["epsilon"] = data.epsilon;
  j["ransac_inliers"] = r.ransac_inliers;
  j["preprocess_fixings"] = r.preprocess_fixings;
  j["sdp_solves"] = r.sdp_solves;
  j["sdp_failures"] = r.sdp_failures;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

}  // namespace certigeo::similarity
