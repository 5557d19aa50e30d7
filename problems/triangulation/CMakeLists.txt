# certigeo_triangulation: every .cc in this folder (relaxations, certificate, solve, JSON,
# plus the MLESAC baseline and the synthetic scenes), globbed so new files need no edit here.
file(GLOB triangulation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(certigeo_triangulation ${triangulation_sources})
certigeo_library(certigeo_triangulation)
target_link_libraries(certigeo_triangulation PUBLIC certigeo_sdp Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt)
certigeo_warnings(certigeo_triangulation)
certigeo_unity(certigeo_triangulation)
certigeo_register_problem_library(certigeo_triangulation)
