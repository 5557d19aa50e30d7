# certigeo::io — readers/writers for COLMAP sparse models, GPS CSV / kapture GNSS records, and
# geodetic <-> local ENU conversion (GeographicLib::LocalCartesian).

# GeographicLib: Debian ships only a Find module (no config file, no imported target);
# cmake/certigeoFindGeographicLib.cmake makes the target either way (the installed package
# config repeats the lookup for consumers of the static library).
certigeo_find_geographiclib(REQUIRED)

add_library(certigeo_io STATIC
  colmap_model.cc
  colmap_text.cc
  colmap_binary.cc
  gps.cc
  enu.cc
  strecha.cc
  text_util.cc
)
certigeo_library(certigeo_io)
target_link_libraries(certigeo_io PUBLIC Eigen3::Eigen PRIVATE GeographicLib::GeographicLib)
certigeo_warnings(certigeo_io)
certigeo_unity(certigeo_io)
