# Unity builds (CMake's UNITY_BUILD) for the targets whose files share heavy headers: the
# problem modules, io, api, the CLI and the tests.  Their files include Eigen, GoogleTest,
# CLI11 or nlohmann::json and instantiate the same Eigen decompositions; compiled a batch at a
# time they are parsed and instantiated once per batch instead of once per file, which halves
# a clean build on 2 cores.  Every .cc must therefore give its internal (anonymous-namespace)
# names file-specific spellings.  The solver (sdp/) stays file by file: it gains little, and
# its object code does not depend on the batching.
# -DCERTIGEO_UNITY_BUILD=OFF compiles file by file (one diagnostic context per file).
option(CERTIGEO_UNITY_BUILD
       "Compile the problem modules, io, api, the CLI and the tests as unity builds" ON)

function(certigeo_unity target)
  if(CERTIGEO_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()
