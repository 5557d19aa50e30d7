// `certigeo sdp FILE.dat-s [--json]`: solve an SDPA-format SDP with the embedded solver and
// print the certificate.  Objective convention: SDPA's (see docs/sdp.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "api/sdp_result.h"
#include "sdp/solver.h"
#include "tools/commands.h"
#include "tools/verbosity.h"

namespace certigeo::cli::cmd_sdp {

namespace {

struct SdpArgs {
  std::string file;
  bool json = false;
  bool verbose = false;
  sdp::Settings settings;
};

void PrintHuman(const sdp::Solution& sol, bool verified, const std::string& note) {
  const auto& c = sol.cert;
  std::printf("status            %s (%s)\n", sdp::ToString(sol.status), sol.message.c_str());
  std::printf("primal objective  %.12e   (c'x, SDPA convention)\n", c.primal_obj);
  std::printf("dual objective    %.12e   (F0.Y)\n", c.dual_obj);
  std::printf("gap               %.3e abs, %.3e rel\n", c.gap_abs, c.gap_rel);
  std::printf("residuals         primal %.3e, dual %.3e\n", c.res_primal, c.res_dual);
  std::printf("min eigenvalues   X %.3e, Z %.3e\n", c.min_eig_X, c.min_eig_Z);
  std::printf("safe bounds       [%.12e, %.12e]\n", c.safe_lower_bound, c.safe_upper_bound);
  std::string restarts;
  if (sol.restarts > 0) {
    restarts = " (" + std::to_string(sol.restarts) +
               (sol.restarts == 1 ? " restart)" : " restarts)");
  }
  std::printf("iterations        %d in %.4f s%s%s\n", sol.iterations, sol.time.solve_s,
              restarts.c_str(), sol.extended_precision ? ", point from the 113-bit re-solve" : "");
  std::printf("certificate       %s%s%s\n", verified ? "verified" : "NOT verified",
              verified ? "" : ": ", verified ? "" : note.c_str());
}

int Run(const SdpArgs& args) {
  sdp::Settings settings = args.settings;
  settings.verbose = args.verbose || Verbose();
  const api::SdpResponse r = api::SolveSdpaFile(args.file, settings);
  if (r.outcome == api::Outcome::BadInput) {
    std::cerr << "certigeo sdp: " << r.error << "\n";
    return kExitBadInput;
  }
  const bool verified = r.outcome == api::Outcome::Certified;
  if (args.json) {
    std::cout << r.result.dump(2) << "\n";
  } else {
    PrintHuman(r.solution, verified,
               verified ? std::string() : r.result.value("certificate_note", std::string()));
  }
  return api::ExitCode(r.outcome);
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
  cmd->add_flag("!--no-extended-precision", args->settings.extended_precision,
                "after a numerical_error, do not re-solve in 113-bit floating point");
  cmd->add_option("--threads", args->settings.threads,
                  "threads for a large solve: Schur system of order >= 1000 or a PSD block of "
                  "order >= 300 (0 = all cores, 1 = one)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredSdp = RegisterTopCommand("sdp", &RegisterSdpCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_sdp
