// `certigeo sdp FILE.dat-s [--json]`: solve an SDPA-format SDP with the embedded solver and
// print the certificate.  Objective convention: SDPA's (see docs/sdp.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "sdp/certificate.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"
#include "tools/commands.h"
#include "tools/json_util.h"

namespace certigeo::cli {

namespace {

struct SdpArgs {
  std::string file;
  bool json = false;
  bool verbose = false;
  sdp::Settings settings;
};

nlohmann::json ToJson(const sdp::ConicProblem& problem, const sdp::Solution& sol, bool verified,
                      const std::string& verify_note) {
  const auto& c = sol.cert;
  nlohmann::json j;
  j["status"] = sdp::ToString(sol.status);
  j["message"] = sol.message;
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
  j["ray_residual"] = Number(c.ray_residual);
  nlohmann::json ex = nlohmann::json::array(), ez = nlohmann::json::array();
  for (double v : c.block_min_eig_X) ex.push_back(Number(v));
  for (double v : c.block_min_eig_Z) ez.push_back(Number(v));
  j["block_min_eig_X"] = ex;
  j["block_min_eig_Z"] = ez;
  j["certificate_verified"] = verified;
  if (!verified) j["certificate_note"] = verify_note;
  j["iterations"] = sol.iterations;
  j["solve_time_s"] = sol.time.solve_s;
  j["setup_time_s"] = sol.time.setup_s;
  j["num_vars"] = problem.num_vars();
  j["num_blocks"] = problem.num_blocks();
  return j;
}

void PrintHuman(const sdp::Solution& sol, bool verified, const std::string& note) {
  const auto& c = sol.cert;
  std::printf("status            %s (%s)\n", sdp::ToString(sol.status), sol.message.c_str());
  std::printf("primal objective  %.12e   (c'x, SDPA convention)\n", c.primal_obj);
  std::printf("dual objective    %.12e   (F0.Y)\n", c.dual_obj);
  std::printf("gap               %.3e abs, %.3e rel\n", c.gap_abs, c.gap_rel);
  std::printf("residuals         primal %.3e, dual %.3e\n", c.res_primal, c.res_dual);
  std::printf("min eigenvalues   X %.3e, Z %.3e\n", c.min_eig_X, c.min_eig_Z);
  std::printf("safe bounds       [%.12e, %.12e]\n", c.safe_lower_bound, c.safe_upper_bound);
  std::printf("iterations        %d in %.4f s\n", sol.iterations, sol.time.solve_s);
  std::printf("certificate       %s%s%s\n", verified ? "verified" : "NOT verified",
              verified ? "" : ": ", verified ? "" : note.c_str());
}

int Run(const SdpArgs& args) {
  sdp::SdpaError err;
  auto problem = sdp::ReadSdpa(args.file, &err);
  if (!problem) {
    std::cerr << "certigeo sdp: " << err.message << "\n";
    return kExitBadInput;
  }
  sdp::Settings settings = args.settings;
  settings.verbose = args.verbose;
  std::string why;
  if (!settings.Validate(&why)) {
    std::cerr << "certigeo sdp: invalid settings: " << why << "\n";
    return kExitBadInput;
  }
  const sdp::Solution sol = sdp::Solve(*problem, settings);
  if (sol.status == sdp::Status::InvalidInput) {
    std::cerr << "certigeo sdp: " << sol.message << "\n";
    return kExitBadInput;
  }
  std::string note;
  const bool verified = sdp::VerifyCertificate(*problem, sol, settings, &note);
  if (args.json) {
    std::cout << ToJson(*problem, sol, verified, note).dump(2) << "\n";
  } else {
    PrintHuman(sol, verified, note);
  }
  return verified ? kExitCertified : kExitUncertified;
}

void RegisterSdpCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SdpArgs>();
  CLI::App* cmd = app->add_subcommand(
      "sdp", "Solve an SDP in SDPA sparse format (.dat-s) and print its certificate");
  cmd->add_option("file", args->file, "problem file (.dat-s)")->required();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_flag("-v,--verbose", args->verbose, "print the iteration log to stderr");
  cmd->add_option("--max-iter", args->settings.max_iter, "iteration limit")->capture_default_str();
  cmd->add_option("--time-limit", args->settings.time_limit_s, "time limit in seconds (0 = none)");
  cmd->add_option("--tol-gap", args->settings.tol_gap_rel, "relative gap tolerance")
      ->capture_default_str();
  cmd->add_option("--tol-feas", args->settings.tol_feas, "relative feasibility tolerance")
      ->capture_default_str();
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegistered = RegisterTopCommand("sdp", &RegisterSdpCommand);

}  // namespace

}  // namespace certigeo::cli
