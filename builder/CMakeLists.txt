# handpose_builder: renders the posed hand off-screen and builds pose databases.
add_library(handpose_builder
  src/build_journal.cc
  src/database_builder.cc
  src/entry_renderer.cc
  src/natural_pose_prior.cc
  src/offscreen_renderer.cc
  src/pose_grid.cc
  src/progress_bar.cc
  src/test_clip.cc
  src/test_set.cc
)
target_include_directories(handpose_builder PUBLIC include)
target_link_libraries(handpose_builder PUBLIC handpose_shared
  PRIVATE PkgConfig::OSMESA TBB::tbb yaml-cpp nlohmann_json::nlohmann_json)

# handdb: the database tool (features, render, and what the builder issue adds).
add_executable(handdb
  tools/handdb.cc
  tools/command_build.cc
  tools/command_clip.cc
  tools/command_diff.cc
  tools/command_grid.cc
  tools/command_inspect.cc
  tools/command_merge.cc
  tools/command_verify.cc
  tools/command_features.cc
  tools/command_render.cc
  tools/command_testset.cc
)
target_link_libraries(handdb PRIVATE handpose_builder CLI11::CLI11 nlohmann_json::nlohmann_json)
