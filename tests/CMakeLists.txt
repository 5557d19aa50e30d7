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
  certigeo_unity(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

certigeo_test_folder(certigeo_sdp_tests sdp certigeo_sdp)
certigeo_test_folder(certigeo_bnb_tests bnb certigeo_bnb)
certigeo_test_folder(certigeo_io_tests io certigeo_io)

# CLI tests run the real binary (not built with -DCERTIGEO_BUILD_TOOLS=OFF).
if(TARGET certigeo)
  certigeo_test_folder(certigeo_cli_tests cli nlohmann_json::nlohmann_json certigeo_sdp)
  if(TARGET certigeo_cli_tests)
    # The SVG writer's unit tests (plot_test.cc) link it directly; the rest run the binary.
    target_sources(certigeo_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/svg_plot.cc)
    target_compile_definitions(certigeo_cli_tests PRIVATE CERTIGEO_BINARY="$<TARGET_FILE:certigeo>")
    add_dependencies(certigeo_cli_tests certigeo)
  endif()
endif()
certigeo_test_folder(certigeo_similarity_tests similarity certigeo_similarity)
# Problem modules that are not there yet are skipped by certigeo_test_folder (no *_test.cc).
certigeo_test_folder(certigeo_absolute_pose_tests absolute_pose certigeo_absolute_pose)
certigeo_test_folder(certigeo_relative_pose_tests relative_pose certigeo_relative_pose)
certigeo_test_folder(certigeo_triangulation_tests triangulation certigeo_triangulation)
# Degenerate geometry across every kind, through the public api (docs/degenerate.md).
certigeo_test_folder(certigeo_degenerate_tests degenerate certigeo_api)

# ---- Installed package: cmake --install + a downstream find_package(certigeo) project --------
# (tests/downstream/, docs/cpp_library.md).  Installs the whole build tree into a scratch
# prefix, so run it after a full `cmake --build` (as ctest always is): every installed target
# must exist.  RUN_SERIAL: it compiles a project of its own.
add_test(NAME certigeo_downstream
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DPREFIX=${CMAKE_BINARY_DIR}/install-test
    -DWORK_DIR=${CMAKE_BINARY_DIR}/downstream-test
    -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DEXPECT_CLI=$<TARGET_EXISTS:certigeo>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream_test.cmake)
set_tests_properties(certigeo_downstream PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS install)
# ---- end of the installed-package block ------------------------------------------------------

# ---- Python package: pytest over tests/python (python/, docs/python.md) ----------------------
# -DCERTIGEO_PYTHON_EXECUTABLE=<python>: a python with numpy, pytest (and ray for the batch
# tests), e.g. the venv's that `bash scripts/setup_python.sh [--deps-only]` prints.  With
# -DCERTIGEO_PYTHON=ON the extension built here is tested (PYTHONPATH=<build>/python);
# otherwise the certigeo installed in that python.
set(CERTIGEO_PYTHON_EXECUTABLE "" CACHE FILEPATH
    "Python that runs tests/python under CTest (scripts/setup_python.sh prints one)")
if(CERTIGEO_PYTHON_EXECUTABLE)
  add_test(NAME python_tests
           COMMAND ${CERTIGEO_PYTHON_EXECUTABLE} -m pytest tests/python -q -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(python_test_env "")
  if(TARGET certigeo_python_core)
    list(APPEND python_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endif()
  if(TARGET certigeo)
    list(APPEND python_test_env "CERTIGEO_BINARY=$<TARGET_FILE:certigeo>")
  endif()
  # RUN_SERIAL: the Ray tests start local Ray instances sized for the whole (2-core) machine.
  set_tests_properties(python_tests PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE LABELS python
                       ENVIRONMENT "${python_test_env}")
endif()
# ---- end of the Python block -----------------------------------------------------------------
