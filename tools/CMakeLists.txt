add_executable(certigeo
  certigeo_main.cc
  cmd_sdp.cc
)
target_include_directories(certigeo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo PRIVATE certigeo_sdp nlohmann_json::nlohmann_json CLI11::CLI11)
certigeo_warnings(certigeo)
