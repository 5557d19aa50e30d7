# certigeo_find_geographiclib([REQUIRED]): makes sure the target GeographicLib::GeographicLib
# exists.  Upstream GeographicLib 2.x installs a CMake config with that target; Debian ships
# only a Find module with variables, so otherwise we look for the header and library ourselves
# and wrap them in an imported target.  Used by io/ and by the installed certigeoConfig.cmake
# (certigeo_io links the target, so consumers of the static library need it as well).
# Sets GeographicLib_FOUND in the caller's scope.
function(certigeo_find_geographiclib)
  cmake_parse_arguments(arg "REQUIRED" "" "" ${ARGN})
  if(NOT TARGET GeographicLib::GeographicLib)
    find_package(GeographicLib CONFIG QUIET)
  endif()
  if(NOT TARGET GeographicLib::GeographicLib)
    find_path(CERTIGEO_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
    find_library(CERTIGEO_GEOGRAPHICLIB_LIBRARY NAMES GeographicLib Geographic)
    mark_as_advanced(CERTIGEO_GEOGRAPHICLIB_INCLUDE_DIR CERTIGEO_GEOGRAPHICLIB_LIBRARY)
    if(CERTIGEO_GEOGRAPHICLIB_INCLUDE_DIR AND CERTIGEO_GEOGRAPHICLIB_LIBRARY)
      # GLOBAL so that every directory linking certigeo_io (tests, tools) resolves the name.
      add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED GLOBAL)
      set_target_properties(GeographicLib::GeographicLib PROPERTIES
        IMPORTED_LOCATION "${CERTIGEO_GEOGRAPHICLIB_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${CERTIGEO_GEOGRAPHICLIB_INCLUDE_DIR}")
    endif()
  endif()
  if(TARGET GeographicLib::GeographicLib)
    set(GeographicLib_FOUND TRUE PARENT_SCOPE)
  else()
    set(GeographicLib_FOUND FALSE PARENT_SCOPE)
    if(arg_REQUIRED)
      message(FATAL_ERROR "GeographicLib not found (header GeographicLib/LocalCartesian.hpp and "
                          "library GeographicLib); set CMAKE_PREFIX_PATH to its prefix.")
    endif()
  endif()
endfunction()
