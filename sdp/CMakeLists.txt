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
  presolve.cc
  solver.cc
)
certigeo_library(certigeo_sdp)
target_link_libraries(certigeo_sdp PUBLIC Eigen3::Eigen PRIVATE LAPACK::LAPACK)
certigeo_warnings(certigeo_sdp)
