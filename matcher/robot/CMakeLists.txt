# handpose_robot: the human hand onto a Barrett BH8 — the mapping, the safety
# guard, and the outputs (the BH8 serial link, the UDP joint stream). It knows
# poses and joints, not cameras: the matcher drives it.
handpose_library(NAME robot INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/barrett_mapping.cc src/hand_to_barrett.cc src/safety_guard.cc src/serial_port.cc
          src/barrett_serial_link.cc src/udp_joint_stream.cc
  PUBLIC handpose_hand handpose_barrett
  PRIVATE fmt::fmt yaml-cpp nlohmann_json::nlohmann_json)

if(HANDPOSE_BUILD_BENCHMARKS AND HANDPOSE_BUILD_SIMULATOR)
  # Mappings, the guard, and line round trips to the simulator.
  add_executable(bench_robot bench/robot_bench.cc)
  target_link_libraries(bench_robot PRIVATE handpose_robot handpose_robot_sim
                        benchmark::benchmark handpose_warnings)
endif()
