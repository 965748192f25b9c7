// The main of both nodes: ros::init, SIGINT/SIGTERM to a stop flag the node's
// loop checks (a frame in hand is finished), the libraries' log to rosout, and
// the tools' error tiers and exit codes (docs/exit-codes.md).
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <csignal>

#include "handpose/core/cli_main.h"
#include "handpose/core/log.h"

namespace handpose::ros_node {

inline std::atomic<int> g_stop{0};
extern "C" inline void OnStopSignal(int) { g_stop = 1; }

inline int RunNode(int argc, char** argv, const char* node_name, const char* program,
                   const cli::Action& run) {
  ros::init(argc, argv, node_name, ros::init_options::NoSigintHandler);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  SetLogSink(
      [](LogLevel, std::string_view m) { ROS_INFO("%.*s", static_cast<int>(m.size()), m.data()); });
  return cli::RunReportingErrors(program, run);
}

}  // namespace handpose::ros_node
