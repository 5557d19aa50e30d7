cmake_minimum_required(VERSION 3.18)
project(certigeo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python extension (a shared object), so they need PIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(CERTIGEO_BUILD_TESTS "Build the test suite" ON)
option(CERTIGEO_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CERTIGEO_FUZZ "Build libFuzzer harnesses (clang)" OFF)

# No -march=native: Debian's OpenGV is built for baseline x86-64 and crashes when Eigen code
# compiled with AVX is interposed across its .so boundary (see ../shared/notes/dependencies.md).
include(cmake/Warnings.cmake)
include(cmake/certigeoLibrary.cmake)
include(cmake/certigeoUnity.cmake)
if(CERTIGEO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops assuming glibc's 16-byte malloc alignment and switches to its own
  # aligned allocator, while Debian's (unsanitized) libopengv was built with the assumption.
  # The Eigen templates both instantiate are merged at load time, so a buffer allocated by one
  # convention was freed by the other (ASan "bad-free" in opengv::fivept_nister).  ASan's malloc
  # is 16-byte aligned on x86-64: keep the assumption so both sides agree, as in Release.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(LAPACK REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt 2.7 REQUIRED)
# Peers of the comparison tool (OpenGV RANSAC, OpenCV solvePnPRansac / findEssentialMat).
find_package(opengv REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)

add_subdirectory(sdp)
add_subdirectory(bnb)
add_subdirectory(io)
add_subdirectory(problems)
add_subdirectory(api)
option(CERTIGEO_BUILD_TOOLS "Build the certigeo command-line tool (tools/)" ON)
if(CERTIGEO_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
option(CERTIGEO_PYTHON "Build the Python extension certigeo._core (python/, docs/python.md)" OFF)
if(CERTIGEO_PYTHON)
  add_subdirectory(python)
endif()
if(CERTIGEO_FUZZ)
  add_subdirectory(fuzz)
endif()

# `cmake --install`: headers, libraries, the CLI and the CMake package (find_package(certigeo)),
# after every library target exists; see docs/cpp_library.md.
include(cmake/certigeoInstall.cmake)

if(CERTIGEO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
