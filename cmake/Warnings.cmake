# Project-wide warning set; applied with certigeo_warnings(target).
function(certigeo_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                         -Wconversion -Wno-sign-conversion)
endfunction()
