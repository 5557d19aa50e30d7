add_library(certigeo_relative_pose
  relative_pose_data.cc
  synthetic_scene.cc
  geometry.cc
  sphere_consensus.cc
  rotation_search.cc
  epipole_search.cc
  incumbent_search.cc
  refinement.cc
  relaxation.cc
  solve_relative_pose.cc
  relative_pose_json.cc
)
certigeo_library(certigeo_relative_pose)
target_link_libraries(certigeo_relative_pose PUBLIC certigeo_sdp certigeo_problem_common certigeo_bnb Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt opengv)
certigeo_warnings(certigeo_relative_pose)
certigeo_unity(certigeo_relative_pose)
certigeo_register_problem_library(certigeo_relative_pose)
