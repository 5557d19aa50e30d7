# One library per problem module, each in its own folder with its own CMakeLists.txt; a new
# problem is a new folder (see problems/README.md). The CLI links every registered library.
function(certigeo_register_problem_library target)
  set_property(GLOBAL APPEND PROPERTY CERTIGEO_PROBLEM_LIBRARIES ${target})
endfunction()

file(GLOB problem_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS problem_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
