# ctest test certigeo_downstream (tests/CMakeLists.txt): `cmake --install` the build tree into a
# scratch prefix, configure and build tests/downstream against that prefix alone, run it.
#   cmake -DBUILD_DIR=<build> -DSOURCE_DIR=<tests/downstream> -DPREFIX=<scratch prefix>
#         -DWORK_DIR=<scratch build> [-DCONFIG=Release] [-DGENERATOR=Ninja] [-DCXX_COMPILER=...]
#         [-DEXPECT_CLI=1]   (bin/certigeo must be installed too)
#         -P run_downstream_test.cmake
# The build tree must be fully built first (ctest runs after `cmake --build`): an install of a
# partial build fails here with CMake's "file INSTALL cannot find" message.
cmake_minimum_required(VERSION 3.18)

foreach(var BUILD_DIR SOURCE_DIR PREFIX WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_downstream_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "downstream test: ${step} failed (${rc}):\n${out}")
  endif()
  message(STATUS "downstream test: ${step} ok")
endfunction()

# Fresh prefix and build each time, so nothing stale is found.
file(REMOVE_RECURSE ${PREFIX} ${WORK_DIR})

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --config ${CONFIG})
if(NOT EXISTS ${PREFIX}/include/certigeo/sdp/solver.h)
  message(FATAL_ERROR "downstream test: the install lacks include/certigeo/sdp/solver.h")
endif()
if(EXPECT_CLI AND NOT EXISTS ${PREFIX}/bin/certigeo)  # the CLI is optional (CERTIGEO_BUILD_TOOLS)
  message(FATAL_ERROR "downstream test: the install lacks bin/certigeo")
endif()

# Only the scratch prefix on the search path; the package registry off, so that a certigeo
# config elsewhere (the build tree, /usr/local) cannot stand in for the one just installed.
set(configure_args -S ${SOURCE_DIR} -B ${WORK_DIR} -DCMAKE_BUILD_TYPE=${CONFIG}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
  list(APPEND configure_args -G ${GENERATOR})
endif()
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
run("configure downstream" ${CMAKE_COMMAND} ${configure_args})

file(STRINGS ${WORK_DIR}/CMakeCache.txt certigeo_dir REGEX "^certigeo_DIR:")
string(REGEX REPLACE "^certigeo_DIR:[A-Z]+=" "" certigeo_dir "${certigeo_dir}")
file(REAL_PATH ${PREFIX} real_prefix)
file(REAL_PATH "${certigeo_dir}" real_certigeo_dir)
string(FIND "${real_certigeo_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "downstream test: found certigeo in ${certigeo_dir}, not under ${PREFIX}")
endif()

run("build downstream" ${CMAKE_COMMAND} --build ${WORK_DIR} --config ${CONFIG} -j 2)

find_program(exe certigeo_downstream PATHS ${WORK_DIR} ${WORK_DIR}/${CONFIG} NO_DEFAULT_PATH
             NO_CACHE)
if(NOT exe)
  message(FATAL_ERROR "downstream test: no certigeo_downstream executable in ${WORK_DIR}")
endif()
execute_process(COMMAND ${exe} RESULT_VARIABLE rc)  # its check lines go straight to the log
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "downstream test: certigeo_downstream failed (${rc})")
endif()
message(STATUS "downstream test: certigeo_downstream passed")
