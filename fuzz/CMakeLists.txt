# libFuzzer harnesses (clang only).  Enabled with -DCERTIGEO_FUZZ=ON in a separate build dir:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCERTIGEO_FUZZ=ON -DCERTIGEO_BUILD_TESTS=OFF
# Sanitizer and coverage flags are attached to targets here, so they apply only to a fuzz build.
# Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CERTIGEO_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

set(CERTIGEO_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers for the fuzz build")
set(_fuzz_cflags -fsanitize=fuzzer-no-link,${CERTIGEO_FUZZ_SANITIZERS}
                 -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# Instrument the project libraries (coverage for libFuzzer + ASan/UBSan).  Everything that links
# them (the CLI, the harnesses) gets the sanitizer runtime through the INTERFACE link option.
foreach(lib certigeo_sdp certigeo_bnb certigeo_io certigeo_problem_common certigeo_similarity
            certigeo_absolute_pose
            certigeo_relative_pose certigeo_triangulation)
  target_compile_options(${lib} PRIVATE ${_fuzz_cflags})
  target_link_options(${lib} INTERFACE -fsanitize=${CERTIGEO_FUZZ_SANITIZERS})
  # Same Eigen allocator convention as the unsanitized libopengv (see the top CMakeLists.txt).
  target_compile_definitions(${lib} PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endforeach()
if(TARGET certigeo)
  target_compile_options(certigeo PRIVATE -fsanitize=${CERTIGEO_FUZZ_SANITIZERS})
endif()

function(certigeo_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${CERTIGEO_FUZZ_SANITIZERS}
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${CERTIGEO_FUZZ_SANITIZERS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

certigeo_fuzzer(fuzz_sdpa certigeo_sdp)
certigeo_fuzzer(fuzz_similarity_json certigeo_similarity nlohmann_json::nlohmann_json)
certigeo_fuzzer(fuzz_problem_json certigeo_absolute_pose certigeo_relative_pose
                certigeo_triangulation nlohmann_json::nlohmann_json)
certigeo_fuzzer(fuzz_gps_csv certigeo_io)
certigeo_fuzzer(fuzz_colmap_text certigeo_io)
certigeo_fuzzer(fuzz_colmap_binary certigeo_io)
