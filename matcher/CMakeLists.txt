# handpose_matcher: the runtime estimator — hand extraction from camera frames,
# the two-stage search over a memory-mapped database, blending and filtering.
add_library(handpose_matcher
  src/error_report.cc
  src/evaluation.cc
  src/frame_source.cc
  src/hand_extractor.cc
  src/image_sequence.cc
  src/placement.cc
  src/plots.cc
  src/pose_estimator.cc
  src/pose_search.cc
  src/result_writer.cc
  src/temporal_filter.cc
  src/barrett_mapping.cc
  src/hand_to_barrett.cc
  src/safety_guard.cc
  src/serial_port.cc
  src/barrett_serial_link.cc
  src/udp_joint_stream.cc
  src/view_plausibility.cc
)
target_include_directories(handpose_matcher PUBLIC include)
target_link_libraries(handpose_matcher PUBLIC handpose_shared TBB::tbb
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)

add_executable(handmatch
  tools/handmatch.cc
  tools/command_eval.cc
  tools/command_eval_file.cc
  tools/command_run.cc
)
target_link_libraries(handmatch PRIVATE handpose_matcher CLI11::CLI11 ${OpenCV_LIBS})

# handpose_robot_sim: the simulated Barrett hand (MuJoCo) behind a pseudo-terminal.
# It shares only the core (the BH8's kinematics and protocol) with the matcher, so
# the driver and the simulator cannot agree by accident.
add_library(handpose_robot_sim
  src/robot_sim/barrett_sim.cc
  src/robot_sim/barrett_serial_server.cc
  src/robot_sim/sim_report.cc
)
target_include_directories(handpose_robot_sim PUBLIC include)
target_link_libraries(handpose_robot_sim PUBLIC handpose_shared
  PRIVATE handpose_mujoco PkgConfig::OSMESA nlohmann_json::nlohmann_json ${OpenCV_LIBS})

add_executable(handrobot-sim tools/handrobot_sim.cc)
target_link_libraries(handrobot-sim PRIVATE handpose_robot_sim CLI11::CLI11 ${OpenCV_LIBS})
