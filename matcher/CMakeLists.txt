# The runtime side: the estimator (this folder), the robot drive (robot/), the
# simulated Barrett hand (robot_sim/), the evaluation (eval/) and handmatch (tools/).
if(HANDPOSE_BUILD_MATCHER)
  add_subdirectory(robot)

  # handpose_matcher: camera streams to joint angles — sources, hand extraction,
  # the plausibility gates, features, search, estimator, placement, filter, and
  # the one frame loop (Pipeline) with its sinks.
  handpose_library(NAME matcher INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
    SOURCES src/frame_source.cc src/image_sequence.cc src/hand_extractor.cc src/hsv_extractor.cc
            src/statistical_extractor.cc src/extraction_kernels.cc src/skin_colour.cc
            src/view_plausibility.cc src/placement.cc src/pose_estimator.cc src/pose_refiner.cc
            src/pose_search.cc src/local_regression.cc
            src/result_writer.cc src/temporal_filter.cc src/stereo_source.cc src/pipeline.cc
            src/robot_sink.cc src/calibration.cc src/operator_view.cc src/arm_pose.cc
    PUBLIC handpose_database handpose_features handpose_hand handpose_render handpose_robot
           opencv_videoio
    PRIVATE fmt::fmt TBB::tbb nlohmann_json::nlohmann_json opencv_calib3d ${CMAKE_DL_LIBS})
  # The extractor's pixel loops are plain loops for GCC to vectorise; it does
  # so for their selects and compares only when it may assume that float
  # operations do not trap (they never do here: no exceptions are enabled).
  # The results are the same bits either way.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(src/extraction_kernels.cc PROPERTIES COMPILE_OPTIONS
                                -fno-trapping-math)
  endif()

  if(HANDPOSE_BUILD_RGBD)
    add_subdirectory(rgbd)
  endif()
  add_subdirectory(eval)
  if(HANDPOSE_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
  if(HANDPOSE_BUILD_ROS)
    add_subdirectory(ros)
  endif()
  handpose_tool(handmatch
    SOURCES tools/handmatch.cc tools/command_eval.cc tools/command_eval_file.cc
            tools/command_run.cc tools/extractor_options.cc tools/estimator_options.cc
            tools/command_calibrate.cc tools/view_sink.cc
    LIBS handpose_matcher handpose_eval handpose_robot fmt::fmt opencv_highgui opencv_calib3d
         ${CMAKE_DL_LIBS})
  if(HANDPOSE_BUILD_RGBD)
    target_sources(handmatch PRIVATE tools/command_rgbd.cc)
    target_link_libraries(handmatch PRIVATE handpose_rgbd nlohmann_json::nlohmann_json)
    target_compile_definitions(handmatch PRIVATE HANDPOSE_WITH_RGBD)
  endif()

  if(HANDPOSE_BUILD_BENCHMARKS)
    # The pipeline end to end; the fit's speed against its accuracy; good
    # frames against garbage (the gates and the minimum confidence); the search
    # against FAISS and hnswlib (they render their queries with the builder).
    add_executable(bench_pipeline bench/pipeline_bench.cc)
    target_link_libraries(bench_pipeline PRIVATE handpose_eval CLI11::CLI11 fmt::fmt
                          handpose_warnings)
    add_executable(bench_refine bench/refine_bench.cc)
    target_link_libraries(bench_refine PRIVATE handpose_eval CLI11::CLI11 fmt::fmt
                          opencv_imgcodecs handpose_warnings)
    add_executable(bench_confidence bench/confidence_bench.cc)
    target_link_libraries(bench_confidence PRIVATE handpose_eval CLI11::CLI11 handpose_warnings)
    if(HANDPOSE_BUILD_BUILDER)
      add_executable(bench_search bench/search_bench.cc)
      target_link_libraries(bench_search PRIVATE handpose_matcher handpose_builder CLI11::CLI11
                            handpose_warnings)
      if(HANDPOSE_WITH_FAISS)
        find_package(faiss REQUIRED)
        find_package(OpenMP REQUIRED)
        target_link_libraries(bench_search PRIVATE faiss OpenMP::OpenMP_CXX)
        target_compile_definitions(bench_search PRIVATE HANDPOSE_WITH_FAISS)
      endif()
    endif()
  endif()
endif()

if(HANDPOSE_BUILD_SIMULATOR)
  add_subdirectory(robot_sim)
endif()
