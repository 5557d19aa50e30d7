// The `certigeo solve` summary of {"kind": "triangulation", ...} (problems/triangulation).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/registry.h"

namespace certigeo::cli::solve_triangulation_kind {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << " (relaxation "
            << j["relaxation_used"].get<std::string>() << ")\n"
            << "point         " << j["point"] << "\n"
            << "inliers       " << j["inliers"] << "\n"
            << "cost          " << j["cost"] << " px^2, lower bound " << j["lower_bound"]
            << ", gap " << j["gap"] << "\n"
            << "eigenvalues   " << j["eigenvalues"] << "\n"
            << "time          " << j["time_s"] << " s" << "\n"
            << "message       " << j["message"].get<std::string>() << "\n";
}

const bool kRegisteredSolveTriangulationKind = RegisterSolveKind("triangulation", &PrintHuman);

}  // namespace

}  // namespace certigeo::cli::solve_triangulation_kind
