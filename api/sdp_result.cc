#include "api/sdp_result.h"

#include <string>

#include "api/json_number.h"
#include "sdp/certificate.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"

namespace certigeo::api {

nlohmann::json SdpResultJson(const sdp::ConicProblem& problem, const sdp::Solution& solution,
                             bool verified, const std::string& verify_note) {
  const sdp::Certificate& c = solution.cert;
  nlohmann::json j;
  j["status"] = sdp::ToString(solution.status);
  j["message"] = solution.message;
  j["primal_objective"] = Number(c.primal_obj);
  j["dual_objective"] = Number(c.dual_obj);
  j["gap_abs"] = Number(c.gap_abs);
  j["gap_rel"] = Number(c.gap_rel);
  j["res_primal"] = Number(c.res_primal);
  j["res_dual"] = Number(c.res_dual);
  j["min_eig_X"] = Number(c.min_eig_X);
  j["min_eig_Z"] = Number(c.min_eig_Z);
  j["safe_lower_bound"] = Number(c.safe_lower_bound);
  j["safe_upper_bound"] = Number(c.safe_upper_bound);
  // Which y proves the upper bound: the returned one, another of the solver's iterates (the
  // final y can sit on the boundary within rounding; a stalled solve passed a lower one), or a
  // blend of the lowest iterate with another witness (Certificate::upper_bound_blend).
  if (c.upper_bound_y.size() == 0) {
    j["safe_upper_bound_witness"] = nullptr;
  } else if (c.upper_bound_blend > 0.0) {
    j["safe_upper_bound_witness"] = "blended_iterate";
  } else {
    j["safe_upper_bound_witness"] =
        c.upper_bound_y == solution.y ? "returned_y" : "earlier_iterate";
  }
  j["ray_residual"] = Number(c.ray_residual);
  // A proof of infeasibility within Settings::y_bound's box (false without a box).
  j["infeasibility_proven"] = c.infeasibility_proven;
  nlohmann::json ex = nlohmann::json::array(), ez = nlohmann::json::array();
  for (double v : c.block_min_eig_X) ex.push_back(Number(v));
  for (double v : c.block_min_eig_Z) ez.push_back(Number(v));
  j["block_min_eig_X"] = ex;
  j["block_min_eig_Z"] = ez;
  j["certificate_verified"] = verified;
  if (!verified) j["certificate_note"] = verify_note;
  j["iterations"] = solution.iterations;
  j["restarts"] = solution.restarts;
  j["extended_precision"] = solution.extended_precision;
  j["solve_time_s"] = solution.time.solve_s;
  j["setup_time_s"] = solution.time.setup_s;
  j["num_vars"] = problem.num_vars();
  j["num_blocks"] = problem.num_blocks();
  return j;
}

SdpResponse SolveSdp(const sdp::ConicProblem& problem, const sdp::Settings& settings) {
  SdpResponse r;
  std::string why;
  if (!settings.Validate(&why)) {
    r.error = "invalid settings: " + why;
    return r;
  }
  r.solution = sdp::Solve(problem, settings);
  if (r.solution.status == sdp::Status::InvalidInput) {
    r.error = r.solution.message;
    return r;
  }
  std::string note;
  const bool verified = sdp::VerifyCertificate(problem, r.solution, settings, &note);
  r.result = SdpResultJson(problem, r.solution, verified, note);
  r.outcome = verified ? Outcome::Certified : Outcome::Uncertified;
  return r;
}

SdpResponse SolveSdpaFile(const std::string& path, const sdp::Settings& settings) {
  sdp::SdpaError err;
  const auto problem = sdp::ReadSdpa(path, &err);
  if (!problem) {
    SdpResponse r;
    r.error = err.message;
    return r;
  }
  return SolveSdp(*problem, settings);
}

}  // namespace certigeo::api
