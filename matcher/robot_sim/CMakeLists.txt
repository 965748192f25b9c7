# handpose_robot_sim: the simulated Barrett hand (MuJoCo) behind a pseudo-terminal.
# It shares only the core (the BH8's kinematics and protocol) with the driver, so
# the driver and the simulator cannot agree by accident.
handpose_library(NAME robot_sim INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/barrett_sim.cc src/barrett_serial_server.cc src/pseudo_terminal.cc
          src/barrett_firmware.cc
  PUBLIC handpose_barrett nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt handpose_mujoco PkgConfig::OSMESA)

# The tool; its report subcommand reads the matcher's results (handpose_eval).
if(HANDPOSE_BUILD_MATCHER)
  handpose_tool(handrobot-sim SOURCES tools/handrobot_sim.cc LIBS handpose_robot_sim handpose_eval)
else()
  handpose_tool(handrobot-sim SOURCES tools/handrobot_sim.cc LIBS handpose_robot_sim)
endif()
