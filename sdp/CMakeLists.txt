add_library(certigeo_sdp
  problem.cc
  compiled_problem.cc
  settings.cc
  sdpa_reader.cc
  sdpa_writer.cc
  certificate.cc
  builders.cc
  cones.cc
  dense_la.cc
  schur.cc
  newton.cc
  solver.cc
)
target_include_directories(certigeo_sdp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_sdp PUBLIC Eigen3::Eigen PRIVATE ${LAPACK_LIBRARIES})
certigeo_warnings(certigeo_sdp)
