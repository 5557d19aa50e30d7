# certigeo::io — readers/writers for COLMAP sparse models, GPS CSV / kapture GNSS records, and
# geodetic <-> local ENU conversion (GeographicLib::LocalCartesian).

# GeographicLib: Debian ships only a Find module (no config file, no imported target).
if(NOT TARGET GeographicLib::GeographicLib)
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib REQUIRED)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  target_include_directories(GeographicLib::GeographicLib INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(GeographicLib::GeographicLib INTERFACE ${GeographicLib_LIBRARIES})
endif()

add_library(certigeo_io STATIC
  colmap_model.cc
  colmap_text.cc
  colmap_binary.cc
  gps.cc
  enu.cc
  strecha.cc
  text_util.cc
)
target_include_directories(certigeo_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_io PUBLIC Eigen3::Eigen PRIVATE GeographicLib::GeographicLib)
certigeo_warnings(certigeo_io)
