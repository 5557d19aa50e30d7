add_library(certigeo_absolute_pose
  absolute_pose_data.cc
  pose_geometry.cc
  conflict_graph.cc
  pose_fit.cc
  incumbent_search.cc
  relaxation.cc
  leaf_decision.cc
  pose_space_bound.cc
  pose_module.cc
  refine.cc
  solve_absolute_pose.cc
  absolute_pose_json.cc
)
certigeo_library(certigeo_absolute_pose)
target_link_libraries(certigeo_absolute_pose PUBLIC certigeo_sdp certigeo_problem_common certigeo_bnb Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt)
certigeo_warnings(certigeo_absolute_pose)
certigeo_unity(certigeo_absolute_pose)
certigeo_register_problem_library(certigeo_absolute_pose)
