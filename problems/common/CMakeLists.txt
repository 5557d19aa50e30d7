# Pieces shared by several problem modules (not a problem module itself).
add_library(certigeo_problem_common orbitope_map.cc)
target_include_directories(certigeo_problem_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_problem_common PUBLIC certigeo_sdp)
certigeo_warnings(certigeo_problem_common)
