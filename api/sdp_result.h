// An SDP solve with its independently verified certificate, as JSON (`certigeo sdp --json`,
// `certigeo.solve_sdp` in Python).  Objective convention: SDPA's (docs/sdp.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "api/solve_problem.h"
#include "sdp/problem.h"
#include "sdp/settings.h"
#include "sdp/solution.h"

namespace certigeo::api {

struct SdpResponse {
  Outcome outcome = Outcome::BadInput;  ///< Certified iff the certificate verified
  sdp::Solution solution;               ///< the solver's raw result (empty for BadInput)
  nlohmann::json result;                ///< status, objectives, gap, residuals, eigenvalues...
  std::string error;                    ///< BadInput only
};

/// Solves `problem` and verifies the certificate with sdp::VerifyCertificate.
SdpResponse SolveSdp(const sdp::ConicProblem& problem, const sdp::Settings& settings);

/// Reads an SDPA sparse file (.dat-s) and solves it; BadInput names the file and line.
SdpResponse SolveSdpaFile(const std::string& path, const sdp::Settings& settings);

/// The JSON of a solution: every certificate field, non-finite numbers as null.
nlohmann::json SdpResultJson(const sdp::ConicProblem& problem, const sdp::Solution& solution,
                             bool verified, const std::string& verify_note);

}  // namespace certigeo::api
