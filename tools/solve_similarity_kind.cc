// The `certigeo solve` summary of {"kind": "similarity", ...} (problems/similarity).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/registry.h"

namespace certigeo::cli::solve_similarity_kind {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::cout << "status        " << j["status"].get<std::string>() << "\n"
            << "inliers       " << j["num_inliers"] << " of " << j["num_points"]
            << " (proven maximum " << j["upper_bound"] << ")\n"
            << "model         scale " << j["model"]["scale"] << ", t " << j["model"]["t"] << "\n"
            << "              R " << j["model"]["R"] << "\n"
            << "search        " << j["nodes"] << " nodes, " << j["sdp_solves"] << " SDP solves, "
            << j["time_s"] << " s\n";
}

const bool kRegisteredSolveSimilarityKind = RegisterSolveKind("similarity", &PrintHuman);

}  // namespace

}  // namespace certigeo::cli::solve_similarity_kind
