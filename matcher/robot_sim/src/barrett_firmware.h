// The simulated hand's command interpreter (internal to handpose_robot_sim):
// one command line of the BH8 protocol (barrett_protocol.h) against the
// simulated hand, as the firmware executes it. The transport and the line
// editing are the serial server's.
#pragma once

#include <array>
#include <string>

#include "handpose/barrett/barrett_protocol.h"
#include "handpose/robot_sim/barrett_sim.h"

namespace handpose::internal {

struct FirmwareReply {
  std::string text;                           // lines before the prompt ("5000\r\n", "ERR 4\r\n")
  int error = 0;                              // kErrNone or the ERR code
  bool motion = false;                        // a motion started: the prompt comes when it ends
  std::array<bool, kBarrettMotors> motors{};  // the motion's motors
};

class BarrettFirmware {
 public:
  explicit BarrettFirmware(BarrettSim* sim) : sim_(sim) {}
  // Executes a non-empty command line.
  FirmwareReply Execute(const std::string& line);

 private:
  FirmwareReply Property(const BarrettCommand& cmd);  // FGET, FSET
  FirmwareReply Motion(const BarrettCommand& cmd);    // HI, HOME, C, O, M, IC, IO

  BarrettSim* sim_;
  bool initialised_ = false;
  int default_step_ = 1000;   // FSET DS
  int default_position_ = 0;  // FSET DP
};

}  // namespace handpose::internal
