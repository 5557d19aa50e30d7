# Project-wide warning set; applied with certigeo_warnings(target).
function(certigeo_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                         -Wconversion -Wno-sign-conversion)
  if(CERTIGEO_SANITIZE)
    # GCC 12 reports -Wmaybe-uninitialized false positives inside libstdc++ (std::regex) when
    # instrumenting for ASan; the Release build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
