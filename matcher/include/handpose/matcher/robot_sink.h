// The robot side of a run as a pipeline sink: each frame's estimate through the
// mapping and the safety guard to the outputs (a BH8 serial link, a UDP joint
// stream). No hand, a refused view or a low confidence reaches the guard as
// "not tracking", so a failed camera never moves the robot.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "handpose/matcher/pipeline.h"
#include "handpose/robot/barrett_serial_link.h"
#include "handpose/robot/hand_to_barrett.h"
#include "handpose/robot/safety_guard.h"

namespace handpose {

struct RobotSinkOptions {
  // barrett:DEVICE (a BH8 serial line) or udp:[HOST:]PORT (the JSON stream).
  std::vector<std::string> outputs;
  std::string mapping_path;  // the human-to-robot mapping (YAML)
  int baud = 9600;
};

class RobotSink : public FrameSink {
 public:
  // Throws InputError on a bad output spec or mapping.
  RobotSink(const RobotSinkOptions& options, const HandModel& model, Handedness hand);
  void Consume(FrameResult* result) override;
  // One frame of any front end: the mapped target (ignored without a hand)
  // through the guard to every output; what was sent.
  RobotFrame Drive(long long frame, double time_s, bool hand, double confidence,
                   const HandPose& pose, const BarrettTarget& mapped);
  const HandToBarrett& mapper() const { return mapper_; }
  // One line per output for the end-of-run report.
  std::vector<std::string> Summaries() const;
  bool ok() const;  // false when an output was never reached

 private:
  HandToBarrett mapper_;
  SafetyGuard guard_;
  std::vector<std::unique_ptr<RobotOutput>> outputs_;
  std::vector<BarrettSerialLink*> links_;
};

}  // namespace handpose
