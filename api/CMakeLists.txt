# The front-end-neutral API: problem JSON in, result JSON out (api/solve_problem.h), SDP solves
# with verified certificates (api/sdp_result.h) and the batch line format (api/batch.h).
add_library(certigeo_api STATIC
  solve_problem.cc
  kind_similarity.cc
  kind_absolute_pose.cc
  kind_relative_pose.cc
  kind_triangulation.cc
  sdp_result.cc
  batch.cc)
target_include_directories(certigeo_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
get_property(problem_libraries GLOBAL PROPERTY CERTIGEO_PROBLEM_LIBRARIES)
target_link_libraries(certigeo_api PUBLIC certigeo_sdp ${problem_libraries}
                      nlohmann_json::nlohmann_json)
set_target_properties(certigeo_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
certigeo_warnings(certigeo_api)
