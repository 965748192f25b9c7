# The tests mirror the source layout: tests/shared for the core, tests/builder,
# tests/matcher (with robot/, robot_sim/ and eval/ below it), and shell tests that
# run the tools as a user does.
find_package(GTest REQUIRED)
include(GoogleTest)

# test_paths.h finds the source tree's models.
add_library(handpose_test_support INTERFACE)
target_include_directories(handpose_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/shared/features)
target_compile_definitions(handpose_test_support INTERFACE
                           HANDPOSE_MODELS_DIR="${HANDPOSE_MODELS_DIR}")
target_link_libraries(handpose_test_support INTERFACE GTest::gtest_main handpose_warnings)

function(handpose_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} handpose_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${T_PROPERTIES})
endfunction()

handpose_gtest(shared_tests
  SOURCES shared/hand/hand_pose_test.cc shared/hand/hand_model_test.cc shared/hand/arm_test.cc
          shared/features/feature_extractor_test.cc shared/features/run_pieces_test.cc
          shared/features/chamfer_distance_test.cc shared/features/reference_point_test.cc
          shared/features/fine_cells_test.cc
          shared/features/forearm_test.cc shared/features/outer_border_test.cc
          shared/features/mask_warp_test.cc
          shared/database/pose_database_test.cc
          shared/rig/camera_rig_test.cc shared/barrett/barrett_hand_test.cc
          shared/core/vector_clones_test.cc
  LIBS handpose_database handpose_barrett hdf5::hdf5)
handpose_gtest(rgbd_io_tests SOURCES shared/rgbd/rgbd_sequence_test.cc
               LIBS handpose_rgbd_io opencv_imgcodecs)

# Test helper: clip frames as image sequences of other pixel types and sizes.
add_executable(convert_frames tools/convert_frames.cc)
target_link_libraries(convert_frames PRIVATE opencv_imgcodecs opencv_videoio CLI11::CLI11)

if(HANDPOSE_BUILD_RGBD)
  handpose_gtest(rgbd_tests
    SOURCES matcher/rgbd/skin_classifier_test.cc matcher/rgbd/euclidean_clusters_test.cc
    LIBS handpose_rgbd handpose_pcl)
endif()

set(grids ${HANDPOSE_MODELS_DIR}/grids)
set(robots ${HANDPOSE_MODELS_DIR}/robots)

if(HANDPOSE_BUILD_BUILDER)
  handpose_gtest(builder_tests
    SOURCES builder/database_builder_test.cc builder/offscreen_renderer_test.cc
            builder/lens_renderer_test.cc
            builder/pose_grid_test.cc builder/synergy_motion_test.cc
    LIBS handpose_builder handpose_render opencv_calib3d)
  set(HANDDB $<TARGET_FILE:handdb>)
  # The command line as a user runs it: render a mask, then read its features back.
  add_test(NAME handdb_render_then_features
    COMMAND sh -c "${HANDDB} render --camera 1 --pose index_pip_flexion=40 --out handdb_side.png && ${HANDDB} features --json handdb_side.png"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(handdb_render_then_features PROPERTIES
    PASS_REGULAR_EXPRESSION "\"status\": \"ok\".*\"forearm_found\": true")
  add_test(NAME handdb_features_missing_file
    COMMAND sh -c "${HANDDB} features /nonexistent/mask.png; echo rc=$?")
  set_tests_properties(handdb_features_missing_file PROPERTIES
    PASS_REGULAR_EXPRESSION "^handdb: /nonexistent/mask.png: cannot open the image\nrc=2")
  add_test(NAME handdb_render_bad_pose
    COMMAND sh -c "${HANDDB} render --pose index_pop=3 --out x.png; echo rc=$?")
  set_tests_properties(handdb_render_bad_pose PROPERTIES
    PASS_REGULAR_EXPRESSION "^handdb: --pose: unknown DOF 'index_pop'\nrc=2")
  add_test(NAME handdb_grid_counts COMMAND handdb grid ${grids}/paper.yaml)
  set_tests_properties(handdb_grid_counts PROPERTIES
    PASS_REGULAR_EXPRESSION "basic.*376320.*additional.*395136.*total +771456")
  # Kill and resume, shards in parallel processes and merge, diff exit codes.
  add_test(NAME handdb_build_kill_resume_shards
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/builder/build_cli_test.sh ${HANDDB} ${grids}/small.yaml)
  set_tests_properties(handdb_build_kill_resume_shards PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # scripts/cluster/ on a real one-node Slurm (munged, slurmctld, slurmd started here).
  add_test(NAME slurm_cluster_build_and_merge
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_cluster_test.sh ${HANDDB}
            ${grids}/small.yaml ${CMAKE_SOURCE_DIR}/scripts/cluster)
  set_tests_properties(slurm_cluster_build_and_merge PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77 LABELS slow)
endif()

if(HANDPOSE_BUILD_MATCHER)
  handpose_gtest(matcher_tests
    SOURCES matcher/frame_source_test.cc matcher/view_plausibility_test.cc
            matcher/hand_extractor_test.cc matcher/pose_search_test.cc
            matcher/temporal_filter_test.cc matcher/operator_view_test.cc
            matcher/arm_pose_test.cc matcher/extraction_kernels_test.cc
            matcher/local_regression_test.cc
    LIBS handpose_matcher)
  handpose_gtest(eval_tests SOURCES matcher/eval/test_set_index_test.cc LIBS handpose_eval)
  # frame_source_test reads the pattern parser and extraction_kernels_test the
  # extractor's kernels, internal to the matcher.
  target_include_directories(matcher_tests PRIVATE ${CMAKE_SOURCE_DIR}/matcher/src)
  handpose_gtest(robot_tests
    SOURCES matcher/robot/barrett_mapping_test.cc matcher/robot/safety_guard_test.cc
            matcher/robot/udp_joint_stream_test.cc
    LIBS handpose_robot nlohmann_json::nlohmann_json)
endif()

if(HANDPOSE_BUILD_MATCHER AND HANDPOSE_BUILD_BUILDER)
  set(HANDMATCH $<TARGET_FILE:handmatch>)
  # Tests that need both rendering and matching (the libraries never depend on each other).
  handpose_gtest(matcher_builder_tests
                 SOURCES matcher/placement_test.cc matcher/pose_refiner_test.cc
                         matcher/calibration_test.cc
                 LIBS handpose_matcher handpose_builder opencv_calib3d)
  add_test(NAME handmatch_run_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/handmatch_cli_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml)
  set_tests_properties(handmatch_run_cli PROPERTIES TIMEOUT 300)
  # The arm pose of paper section 3.4 on rendered arm clips, against the targets.
  add_test(NAME handmatch_arm_pose_on_arm_clips
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/arm_pose_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml ${HANDPOSE_MODELS_DIR}/rigs/arm.yaml)
  set_tests_properties(handmatch_arm_pose_on_arm_clips PROPERTIES TIMEOUT 300)
  add_test(NAME handmatch_eval_small
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/eval/eval_ci_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml)
  set_tests_properties(handmatch_eval_small PROPERTIES TIMEOUT 300)
  add_test(NAME handmatch_extraction_in_real_scenes
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/eval/real_scene_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml)
  set_tests_properties(handmatch_extraction_in_real_scenes PROPERTIES TIMEOUT 300)
  add_test(NAME handmatch_bad_and_odd_input
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/handmatch_input_test.sh ${HANDDB} ${HANDMATCH}
            $<TARGET_FILE:convert_frames> ${grids}/small.yaml)
  # Real time (the signal and pipe checks): not beside other tests' load.
  set_tests_properties(handmatch_bad_and_odd_input PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME handmatch_camera_failures_never_close_the_robot
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/camera_failure_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml ${robots}/bh8_direct.yaml
            ${CMAKE_CURRENT_SOURCE_DIR}/matcher/check_camera_failures.py)
  set_tests_properties(handmatch_camera_failures_never_close_the_robot PROPERTIES TIMEOUT 300)
  if(HANDPOSE_BUILD_PYTHON)
    # The Python module against handmatch run and handdb on the same files.
    add_test(NAME python_module_matches_the_tools
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/matcher/python/handpose_module_test.py
              ${HANDDB} ${HANDMATCH} ${grids}/small.yaml ${HANDPOSE_MODELS_DIR}/clips/demo)
    set_tests_properties(python_module_matches_the_tools PROPERTIES TIMEOUT 300
                         ENVIRONMENT PYTHONPATH=${CMAKE_BINARY_DIR}/python)
    # The operator's viewer: --record, SIGUSR1, and --show under Xvfb (its
    # screenshot in the build folder, to look at).
    add_test(NAME handmatch_viewer_records_and_shows
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/matcher/handmatch_viewer_test.py
              ${HANDDB} ${HANDMATCH} ${grids}/small.yaml ${CMAKE_BINARY_DIR}/viewer_screenshot.png)
    set_tests_properties(handmatch_viewer_records_and_shows PROPERTIES TIMEOUT 300
                         ENVIRONMENT PYTHONPATH=${CMAKE_BINARY_DIR}/python)
  endif()
  add_test(NAME handdb_bad_input_and_damage
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/builder/handdb_input_test.sh ${HANDDB} ${HANDMATCH}
            ${grids}/small.yaml)
  set_tests_properties(handdb_bad_input_and_damage PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # Damaged databases through inspect, verify and run: refused or reported, never served.
  add_test(NAME handdb_fuzz_damaged_databases
    COMMAND sh -c "${HANDDB} build --grid ${grids}/small.yaml --out fuzz.h5 --quiet > /dev/null && ${HANDDB} clip --out fuzz_clip --frames 10 > /dev/null && python3 ${CMAKE_CURRENT_SOURCE_DIR}/builder/fuzz_database.py ${HANDDB} ${HANDMATCH} fuzz.h5 fuzz_clip --copies 30"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(handdb_fuzz_damaged_databases PROPERTIES TIMEOUT 300)
endif()

if(HANDPOSE_BUILD_SIMULATOR AND HANDPOSE_BUILD_MATCHER)
  # The driver against the simulated hand over a real pseudo-terminal; real
  # time, so kept off the cores the other tests load.
  # The BH8's URDF against its MJCF (urdfdom parses the URDF as ROS tools do).
  pkg_check_modules(URDFDOM IMPORTED_TARGET urdfdom)
  if(URDFDOM_FOUND)
    handpose_gtest(robot_model_tests SOURCES matcher/robot_sim/urdf_matches_mjcf_test.cc
                   LIBS handpose_mujoco PkgConfig::URDFDOM Eigen3::Eigen)
  endif()
  handpose_gtest(robot_sim_tests SOURCES matcher/robot_sim/barrett_serial_server_test.cc
                 LIBS handpose_robot handpose_robot_sim PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  if(HANDPOSE_BUILD_BUILDER)
    add_test(NAME robot_drive_end_to_end
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/robot/robot_drive_test.sh ${HANDDB}
              ${HANDMATCH} $<TARGET_FILE:handrobot-sim> ${grids}/small.yaml
              ${robots}/bh8_direct.yaml)
    set_tests_properties(robot_drive_end_to_end PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
    if(HANDPOSE_BUILD_RGBD)
      # The RGB-D front end from a rendered Kinect clip to the simulated hand.
      add_test(NAME rgbd_front_end_to_the_simulated_hand
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/rgbd/rgbd_front_end_test.sh ${HANDDB}
                ${HANDMATCH} $<TARGET_FILE:handrobot-sim>)
      set_tests_properties(rgbd_front_end_to_the_simulated_hand PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
    endif()
    if(HANDPOSE_BUILD_ROS)
      # Both ROS nodes under a real roscore against the simulated hand.
      add_test(NAME ros_nodes_against_the_simulated_hand
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/ros/ros_nodes_test.sh ${HANDDB} ${HANDMATCH}
                $<TARGET_FILE:handrobot-sim> ${grids}/small.yaml ${CMAKE_BINARY_DIR}/ros
                ${CMAKE_BINARY_DIR}/python)
      set_tests_properties(ros_nodes_against_the_simulated_hand PROPERTIES TIMEOUT 300
                           RUN_SERIAL TRUE SKIP_RETURN_CODE 77 LABELS slow)
    endif()
  endif()
endif()

# The installed package and a downstream project built against it.
if(HANDPOSE_BUILD_MATCHER AND HANDPOSE_BUILD_BUILDER)
  add_test(NAME package_install_and_downstream_example
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/install_test.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR})
  set_tests_properties(package_install_and_downstream_example PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

# Every source file as the root .clang-format says.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME clang_format_clean
  COMMAND sh -c "find shared builder matcher tests examples \\( -name '*.cc' -o -name '*.h' \\) -print0 | xargs -0 ${CLANG_FORMAT} --dry-run --Werror"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
