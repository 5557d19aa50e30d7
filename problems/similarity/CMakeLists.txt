add_library(certigeo_similarity
  similarity_data.cc
  scale_bounds.cc
  incumbent_search.cc
  relaxation.cc
  minimax.cc
  rotation_search.cc
  similarity_module.cc
  solve_similarity.cc
  similarity_json.cc
)
certigeo_library(certigeo_similarity)
target_link_libraries(certigeo_similarity PUBLIC certigeo_sdp certigeo_problem_common certigeo_bnb Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt)
certigeo_warnings(certigeo_similarity)
certigeo_unity(certigeo_similarity)
certigeo_register_problem_library(certigeo_similarity)
