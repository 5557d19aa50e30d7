# Generic branch and bound: the engine is a header template over the problem module
# (branch_and_bound.h); its non-template core and helpers are compiled here.
add_library(certigeo_bnb STATIC
  node.cc
  node_queue.cc
  options.cc
  report.cc
  search_state.cc
  thread_pool.cc
)
certigeo_library(certigeo_bnb)
target_link_libraries(certigeo_bnb PUBLIC Threads::Threads)
certigeo_warnings(certigeo_bnb)
