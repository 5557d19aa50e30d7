# `cmake --install <build> [--prefix <dir>]` ships:
#   include/certigeo/{sdp,bnb,io,problems/<module>,api}/*.h   the headers, tree preserved
#   lib/libcertigeo_*.a                                       every library (static, PIC)
#   lib/cmake/certigeo/                                       certigeoConfig.cmake & co.
#   bin/certigeo                                              the CLI (tools/CMakeLists.txt)
# A consumer writes find_package(certigeo) and links certigeo::certigeo (docs/cpp_library.md).
# Install components: "dev" (all of the above but the CLI), "cli" (bin/certigeo); a plain
# `cmake --install` installs every component, a Python wheel build can ask for its own only.
# Included by the top-level CMakeLists.txt after every library target is defined.
include(CMakePackageConfigHelpers)

set(CERTIGEO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/certigeo CACHE STRING
    "Where the CMake package files of certigeo are installed (relative to the prefix)")
mark_as_advanced(CERTIGEO_INSTALL_CMAKEDIR)

# The exported libraries: those set up with certigeo_library(), every registered problem module
# and the api library.  A target that did not go through certigeo_library() (a plain
# ${PROJECT_SOURCE_DIR} include directory, valid in the build tree only) gets the build/install
# include directories, the export name and the certigeo::<name> alias here, so that it can be
# exported all the same.
get_property(certigeo_exported GLOBAL PROPERTY CERTIGEO_EXPORTED_LIBRARIES)
get_property(certigeo_problem_libraries GLOBAL PROPERTY CERTIGEO_PROBLEM_LIBRARIES)
list(APPEND certigeo_exported ${certigeo_problem_libraries})
if(TARGET certigeo_api)
  list(APPEND certigeo_exported certigeo_api)
endif()
list(REMOVE_DUPLICATES certigeo_exported)

foreach(lib IN LISTS certigeo_exported)
  get_target_property(includes ${lib} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT includes)
    set(includes "")
  endif()
  list(FIND includes "${PROJECT_SOURCE_DIR}" raw)
  if(NOT raw EQUAL -1)
    list(REMOVE_ITEM includes "${PROJECT_SOURCE_DIR}")
    list(APPEND includes "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>")
  endif()
  if(NOT includes MATCHES "INSTALL_INTERFACE")
    list(APPEND includes
      "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/certigeo>"
      "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  endif()
  set_property(TARGET ${lib} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${includes}")
  get_target_property(export_name ${lib} EXPORT_NAME)
  if(NOT export_name)
    string(REGEX REPLACE "^certigeo_" "" export_name ${lib})
    set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name})
  endif()
  if(NOT TARGET certigeo::${export_name})
    add_library(certigeo::${export_name} ALIAS ${lib})
  endif()
endforeach()

# The umbrella: everything a C++ user may call, one name.  (The CLI executable owns the plain
# target name "certigeo", hence certigeo_umbrella exported as certigeo::certigeo.)
add_library(certigeo_umbrella INTERFACE)
target_link_libraries(certigeo_umbrella INTERFACE ${certigeo_exported})
set_target_properties(certigeo_umbrella PROPERTIES EXPORT_NAME certigeo)
add_library(certigeo::certigeo ALIAS certigeo_umbrella)

install(TARGETS ${certigeo_exported} certigeo_umbrella
  EXPORT certigeoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  COMPONENT dev)

# Headers: every *.h of the library folders; the internal ones too, since public headers
# include some of them (e.g. the bnb engine is a template over the problem modules).
foreach(dir IN ITEMS sdp bnb io problems api)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/certigeo/${dir}
      COMPONENT dev
      FILES_MATCHING PATTERN "*.h")
  endif()
endforeach()

install(EXPORT certigeoTargets
  NAMESPACE certigeo::
  DESTINATION ${CERTIGEO_INSTALL_CMAKEDIR}
  COMPONENT dev)

set(CERTIGEO_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR})  # for PATH_VARS (made relocatable)
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/certigeoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/certigeoConfig.cmake
  INSTALL_DESTINATION ${CERTIGEO_INSTALL_CMAKEDIR}
  PATH_VARS CERTIGEO_INSTALL_INCLUDEDIR)
# 0.x: SameMajorVersion treats every 0.y as compatible; bump the major on a breaking change.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/certigeoConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/certigeoConfig.cmake
  ${PROJECT_BINARY_DIR}/certigeoConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/certigeoFindGeographicLib.cmake
  DESTINATION ${CERTIGEO_INSTALL_CMAKEDIR}
  COMPONENT dev)
