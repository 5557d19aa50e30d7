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
get_property(problem_libraries GLOBAL PROPERTY CERTIGEO_PROBLEM_LIBRARIES)
target_link_libraries(certigeo_api PUBLIC certigeo_sdp ${problem_libraries}
                      nlohmann_json::nlohmann_json)
certigeo_library(certigeo_api)
certigeo_warnings(certigeo_api)
certigeo_unity(certigeo_api)
