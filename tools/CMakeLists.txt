add_executable(certigeo
  certigeo_main.cc
  cmd_sdp.cc
  cmd_solve.cc
  cmd_register_gps.cc
  cmd_bench.cc
  cmd_bench_similarity.cc
  ${PROJECT_SOURCE_DIR}/bench/sdp_generators.cc
  ${PROJECT_SOURCE_DIR}/bench/csdp_runner.cc
  ${PROJECT_SOURCE_DIR}/bench/similarity_scenes.cc
)
target_include_directories(certigeo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo PRIVATE certigeo_sdp certigeo_similarity certigeo_io nlohmann_json::nlohmann_json CLI11::CLI11)
certigeo_warnings(certigeo)
