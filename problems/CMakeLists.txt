# One library per problem module; each is a small self-contained unit (see problems/README.md).
add_library(certigeo_similarity
  similarity/similarity_data.cc
  similarity/scale_bounds.cc
  similarity/incumbent_search.cc
  similarity/relaxation.cc
  similarity/minimax.cc
  similarity/rotation_search.cc
  similarity/similarity_module.cc
  similarity/solve_similarity.cc
  similarity/similarity_json.cc
)
target_include_directories(certigeo_similarity PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_similarity PUBLIC certigeo_sdp certigeo_bnb Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt)
certigeo_warnings(certigeo_similarity)
