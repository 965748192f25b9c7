# handpose_matcher: the runtime estimator — hand extraction from camera frames,
# the two-stage search over a memory-mapped database, blending and filtering.
add_library(handpose_matcher
  src/error_report.cc
  src/evaluation.cc
  src/frame_source.cc
  src/hand_extractor.cc
  src/placement.cc
  src/plots.cc
  src/pose_estimator.cc
  src/pose_search.cc
  src/result_writer.cc
  src/temporal_filter.cc
)
target_include_directories(handpose_matcher PUBLIC include)
target_link_libraries(handpose_matcher PUBLIC handpose_shared TBB::tbb
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(handmatch
  tools/handmatch.cc
  tools/command_eval.cc
  tools/command_eval_file.cc
  tools/command_run.cc
)
target_link_libraries(handmatch PRIVATE handpose_matcher CLI11::CLI11 ${OpenCV_LIBS})
