# Pieces shared by several problem modules (not a problem module itself).
add_library(certigeo_problem_common orbitope_map.cc rotation.cc)
certigeo_library(certigeo_problem_common)
target_link_libraries(certigeo_problem_common PUBLIC certigeo_sdp)
certigeo_warnings(certigeo_problem_common)
certigeo_unity(certigeo_problem_common)
