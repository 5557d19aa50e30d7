// certigeo::triangulation — the JSON problem file and result (a contract of `certigeo solve`).
//
// Problem: {"kind": "triangulation",
//           "cameras": [{"K": [[fx,s,cx],[0,fy,cy],[0,0,1]], "R": 3x3 (world-to-camera),
//                        "t": [3]}, ...],
//           "observations": [[u, v], ...],          (pixels, origin at the image corner)
//           "threshold_px": 10  or  [10, 12, ...],  (one per view; c_i = threshold_px_i^2)
//           "relaxation": "auto"}                   (t, tf, rt, rtf, auto; optional)
// Result:  {"status", "certified", "point", "inliers", "cost", "lower_bound", "gap",
//           "relaxation_used", "eigenvalues", "errors_px", "dual_certificate", "time_s",
//           "sdp_iterations", "message"}   (non-finite numbers are written as null)
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation {

/// Parses and validates a problem object; false with a message naming the offending field.
bool ParseTriangulationJson(const nlohmann::json& j, TriangulationProblem* problem,
                            std::string* why);

/// The problem as JSON (inverse of ParseTriangulationJson).
nlohmann::json ProblemToJson(const TriangulationProblem& problem);

/// The result object printed by `certigeo solve`.
nlohmann::json ResultToJson(const TriangulationResult& result);

}  // namespace certigeo::triangulation
