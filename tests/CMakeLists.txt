# One gtest executable per folder; every *_test.cc in it is part of that executable.
function(certigeo_test_folder name folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CERTIGEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CERTIGEO_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  certigeo_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

certigeo_test_folder(certigeo_sdp_tests sdp certigeo_sdp)
certigeo_test_folder(certigeo_bnb_tests bnb certigeo_bnb)
certigeo_test_folder(certigeo_io_tests io certigeo_io)

# CLI tests run the real binary.
certigeo_test_folder(certigeo_cli_tests cli nlohmann_json::nlohmann_json)
if(TARGET certigeo_cli_tests)
  target_compile_definitions(certigeo_cli_tests PRIVATE CERTIGEO_BINARY="$<TARGET_FILE:certigeo>")
  add_dependencies(certigeo_cli_tests certigeo)
endif()
certigeo_test_folder(certigeo_similarity_tests similarity certigeo_similarity)
# Problem modules that are not there yet are skipped by certigeo_test_folder (no *_test.cc).
certigeo_test_folder(certigeo_absolute_pose_tests absolute_pose certigeo_absolute_pose)
certigeo_test_folder(certigeo_relative_pose_tests relative_pose certigeo_relative_pose)
certigeo_test_folder(certigeo_triangulation_tests triangulation certigeo_triangulation)
