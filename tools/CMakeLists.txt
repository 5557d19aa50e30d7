# Every tools/*.cc registers its own subcommand (tools/registry.h), and bench/*.cc holds the
# scene generators and peers the benchmarks use; both are compiled into the executable.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${PROJECT_SOURCE_DIR}/bench/*.cc)
add_executable(certigeo ${tool_sources})
target_include_directories(certigeo PRIVATE ${PROJECT_SOURCE_DIR})
get_property(problem_libraries GLOBAL PROPERTY CERTIGEO_PROBLEM_LIBRARIES)
target_link_libraries(certigeo PRIVATE certigeo_api certigeo_sdp certigeo_io ${problem_libraries}
                      nlohmann_json::nlohmann_json CLI11::CLI11
                      opengv ${OpenCV_LIBS})
certigeo_warnings(certigeo)
certigeo_unity(certigeo)

# `cmake --install`: the CLI goes to <prefix>/bin (the libraries: cmake/certigeoInstall.cmake).
install(TARGETS certigeo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
