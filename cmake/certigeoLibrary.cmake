# certigeo_library(<target>): the common setup of every library that `cmake --install` ships.
#  - includes: the project root while building ("sdp/solver.h"), and once installed both
#    <prefix>/include/certigeo (the same "sdp/solver.h" spelling, which the installed headers
#    themselves use) and <prefix>/include (the namespaced <certigeo/sdp/solver.h>);
#  - exported as certigeo::<name> with the "certigeo_" prefix dropped (certigeo_sdp ->
#    certigeo::sdp), with an alias of that name in the build tree too;
#  - recorded in the GLOBAL property CERTIGEO_EXPORTED_LIBRARIES, which cmake/certigeoInstall.cmake
#    installs and links into the umbrella target certigeo::certigeo.
function(certigeo_library target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/certigeo>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  string(REGEX REPLACE "^certigeo_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  if(NOT TARGET certigeo::${export_name})
    add_library(certigeo::${export_name} ALIAS ${target})
  endif()
  set_property(GLOBAL APPEND PROPERTY CERTIGEO_EXPORTED_LIBRARIES ${target})
endfunction()

include(${CMAKE_CURRENT_LIST_DIR}/certigeoFindGeographicLib.cmake)
