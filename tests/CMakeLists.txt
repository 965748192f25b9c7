find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the source layout: tests/shared for the core, tests/builder for the builder.
add_executable(shared_tests
  shared/hand/hand_pose_test.cc
  shared/hand/hand_model_test.cc
  shared/features/feature_extractor_test.cc
  shared/database/pose_database_test.cc
  shared/rig/camera_rig_test.cc
  shared/robot/barrett_hand_test.cc
)
target_include_directories(shared_tests PRIVATE . shared/features)
target_include_directories(shared_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(shared_tests PRIVATE handpose_shared ${HDF5_C_LIBRARIES} GTest::gtest_main)
gtest_discover_tests(shared_tests DISCOVERY_TIMEOUT 60)

add_executable(builder_tests
  builder/database_builder_test.cc
  builder/offscreen_renderer_test.cc
  builder/pose_grid_test.cc
)
target_include_directories(builder_tests PRIVATE .)
target_link_libraries(builder_tests PRIVATE handpose_builder GTest::gtest_main)
gtest_discover_tests(builder_tests DISCOVERY_TIMEOUT 60)

# The command line as a user runs it: render a mask, then read its features back.
set(HANDDB $<TARGET_FILE:handdb>)
add_test(NAME handdb_render_then_features
  COMMAND sh -c "${HANDDB} render --camera 1 --pose index_pip_flexion=40 --out handdb_side.png && ${HANDDB} features --json handdb_side.png"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(handdb_render_then_features PROPERTIES
  PASS_REGULAR_EXPRESSION "\"status\": \"ok\".*\"forearm_found\": true")
# Bad input: one line on stderr naming the problem, exit code 2.
add_test(NAME handdb_features_missing_file
  COMMAND sh -c "${HANDDB} features /nonexistent/mask.png; echo rc=$?")
set_tests_properties(handdb_features_missing_file PROPERTIES
  PASS_REGULAR_EXPRESSION "^handdb: /nonexistent/mask.png: cannot open the image\nrc=2")
add_test(NAME handdb_render_bad_pose
  COMMAND sh -c "${HANDDB} render --pose index_pop=3 --out x.png; echo rc=$?")
set_tests_properties(handdb_render_bad_pose PROPERTIES
  PASS_REGULAR_EXPRESSION "^handdb: --pose: unknown DOF 'index_pop'\nrc=2")

# Kill and resume, shards in parallel processes and merge, diff exit codes.
add_test(NAME handdb_build_kill_resume_shards
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/builder/build_cli_test.sh $<TARGET_FILE:handdb>
          ${HANDPOSE_MODELS_DIR}/grids/small.yaml)
set_tests_properties(handdb_build_kill_resume_shards PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME handdb_grid_counts COMMAND handdb grid ${HANDPOSE_MODELS_DIR}/grids/paper.yaml)
set_tests_properties(handdb_grid_counts PROPERTIES
  PASS_REGULAR_EXPRESSION "basic.*376320.*additional.*395136.*total +771456")

add_executable(matcher_tests
  matcher/frame_source_test.cc
  matcher/view_plausibility_test.cc
  matcher/hand_extractor_test.cc
  matcher/pose_search_test.cc
  matcher/temporal_filter_test.cc
  matcher/barrett_mapping_test.cc
  matcher/safety_guard_test.cc
  matcher/udp_joint_stream_test.cc
)
# frame_source_test reads the pattern parser, internal to the matcher.
target_include_directories(matcher_tests PRIVATE . shared/features ../matcher/src)
target_link_libraries(matcher_tests PRIVATE handpose_matcher nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(matcher_tests DISCOVERY_TIMEOUT 60)

# Tests that need both rendering and matching (the libraries never depend on each other).
add_executable(matcher_builder_tests matcher/placement_test.cc)
target_include_directories(matcher_builder_tests PRIVATE .)
target_link_libraries(matcher_builder_tests PRIVATE handpose_matcher handpose_builder GTest::gtest_main)
gtest_discover_tests(matcher_builder_tests DISCOVERY_TIMEOUT 60)
add_test(NAME handmatch_run_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/handmatch_cli_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> ${HANDPOSE_MODELS_DIR}/grids/small.yaml)
set_tests_properties(handmatch_run_cli PROPERTIES TIMEOUT 300)
add_test(NAME handmatch_eval_small
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/eval_ci_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> ${HANDPOSE_MODELS_DIR}/grids/small.yaml)
set_tests_properties(handmatch_eval_small PROPERTIES TIMEOUT 300)

# The driver against the simulated hand over a real pseudo-terminal.
add_executable(robot_sim_tests matcher/robot_sim/barrett_serial_server_test.cc)
target_include_directories(robot_sim_tests PRIVATE .)
target_link_libraries(robot_sim_tests PRIVATE handpose_matcher handpose_robot_sim GTest::gtest_main)
# Real time: kept off the cores the other tests load.
gtest_discover_tests(robot_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
add_test(NAME robot_drive_end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/robot_drive_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> $<TARGET_FILE:handrobot-sim>
          ${HANDPOSE_MODELS_DIR}/grids/small.yaml ${HANDPOSE_MODELS_DIR}/robots/bh8_direct.yaml)
# Real time: the simulator and the paced clips must not share the cores with other tests.
set_tests_properties(robot_drive_end_to_end PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Test helper: clip frames as image sequences of other pixel types and sizes.
add_executable(convert_frames tools/convert_frames.cc)
target_link_libraries(convert_frames PRIVATE ${OpenCV_LIBS} CLI11::CLI11)
add_test(NAME handmatch_bad_and_odd_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/handmatch_input_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> $<TARGET_FILE:convert_frames> ${HANDPOSE_MODELS_DIR}/grids/small.yaml)
# Real time (the signal and pipe checks): not beside other tests' load.
set_tests_properties(handmatch_bad_and_odd_input PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME handmatch_camera_failures_never_close_the_robot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/matcher/camera_failure_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> ${HANDPOSE_MODELS_DIR}/grids/small.yaml
          ${HANDPOSE_MODELS_DIR}/robots/bh8_direct.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/matcher/check_camera_failures.py)
set_tests_properties(handmatch_camera_failures_never_close_the_robot PROPERTIES TIMEOUT 300)
add_test(NAME handdb_bad_input_and_damage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/builder/handdb_input_test.sh $<TARGET_FILE:handdb>
          $<TARGET_FILE:handmatch> ${HANDPOSE_MODELS_DIR}/grids/small.yaml)
set_tests_properties(handdb_bad_input_and_damage PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# Damaged databases through inspect, verify and run: refused or reported, never served.
add_test(NAME handdb_fuzz_damaged_databases
  COMMAND sh -c "${HANDDB} build --grid ${HANDPOSE_MODELS_DIR}/grids/small.yaml --out fuzz.h5 --quiet > /dev/null && ${HANDDB} clip --out fuzz_clip --frames 10 > /dev/null && python3 ${CMAKE_CURRENT_SOURCE_DIR}/builder/fuzz_database.py ${HANDDB} $<TARGET_FILE:handmatch> fuzz.h5 fuzz_clip --copies 30"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(handdb_fuzz_damaged_databases PROPERTIES TIMEOUT 300)
