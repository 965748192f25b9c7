# handpose_builder: renders the posed hand off-screen (OSMesa) and builds pose
# databases, test clips and test sets; handdb is its tool.
handpose_library(NAME builder INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/build_journal.cc src/database_builder.cc src/entry_renderer.cc src/lens_renderer.cc src/scene_effects.cc
          src/natural_pose_prior.cc src/offscreen_renderer.cc src/pose_grid.cc src/progress_bar.cc
          src/synergy_motion.cc src/board_views.cc
          src/test_clip.cc src/arm_motion.cc src/test_set.cc src/rgbd_clip.cc src/rgbd_scene.cc
  PUBLIC handpose_database handpose_hand handpose_rig handpose_features handpose_rgbd_io
         nlohmann_json::nlohmann_json  # test_clip.h: the conditions as JSON
  PRIVATE fmt::fmt PkgConfig::OSMESA TBB::tbb yaml-cpp opencv_videoio opencv_calib3d)

handpose_tool(handdb
  SOURCES tools/handdb.cc tools/command_build.cc tools/command_clip.cc tools/command_diff.cc
          tools/command_grid.cc tools/command_inspect.cc tools/command_merge.cc
          tools/command_verify.cc tools/command_features.cc tools/command_render.cc
          tools/command_testset.cc tools/command_board_views.cc tools/command_rgbd_clip.cc
  LIBS handpose_builder fmt::fmt nlohmann_json::nlohmann_json)

if(HANDPOSE_BUILD_BENCHMARKS)
  # The feature step on rendered masks (the builder renders them).
  add_executable(bench_features bench/features_bench.cc)
  target_link_libraries(bench_features PRIVATE handpose_builder benchmark::benchmark
                        handpose_warnings)
  # The core's CPU silhouettes against OSMesa's, in one run.
  add_executable(bench_rasterizer bench/rasterizer_bench.cc)
  target_link_libraries(bench_rasterizer PRIVATE handpose_builder handpose_render CLI11::CLI11
                        handpose_warnings)
endif()
