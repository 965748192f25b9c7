// Where the estimate goes each frame, besides the results file: a robot or a
// stream. One interface (Publish per frame), several implementations: the
// Barrett serial link, the UDP joint stream.
#pragma once

#include <optional>
#include <string>

#include "handpose/robot/hand_to_barrett.h"
#include "handpose/robot/safety_guard.h"

namespace handpose {

struct RobotFrame {
  long long frame = 0;
  double time_s = 0;  // stream time
  double wall_s = 0;  // Unix time when it was published
  bool hand = false;
  double confidence = 0;
  HandPose pose;           // the filtered estimate
  BarrettTarget mapped;    // what the mapping asks for
  GuardedCommand command;  // what the safety guard lets through (what is sent)
  // The motor positions the BH8 last read back (a serial link), if any yet.
  std::optional<MotorCounts> read_back;
};

class RobotOutput {
 public:
  virtual ~RobotOutput() = default;
  // Never blocks for long: a slow or dropped link must not stall the estimator.
  virtual void Publish(const RobotFrame& frame) = 0;
  // One line for the end-of-run report.
  virtual std::string Summary() const = 0;
  // False when the output never worked (a robot that was never reached).
  virtual bool ok() const { return true; }
};

}  // namespace handpose
