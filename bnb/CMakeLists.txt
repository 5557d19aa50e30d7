# Generic branch and bound: header-only engine (templated on the problem) plus small helpers.
add_library(certigeo_bnb INTERFACE)
target_include_directories(certigeo_bnb INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_bnb INTERFACE Threads::Threads)
