// Between the mapping and the robot: targets clamped to the joint limits, joint
// speed limited, and a watchdog that holds the hand (or opens it) when tracking
// is lost or uncertain for longer than a timeout. Pure logic on timestamps, so
// every rule is tested without a robot.
#pragma once

#include "handpose/robot/barrett_mapping.h"

namespace handpose {

enum class SafetyState {
  kTracking,  // following the estimate
  kHolding,   // tracking lost, within the timeout: holding the last command
  kWatchdog,  // lost beyond the timeout: holding, or opening when configured
};
const char* SafetyStateName(SafetyState s);

struct GuardedCommand {
  MotorCounts counts{};
  SafetyState state = SafetyState::kTracking;
  bool limited = false;  // the speed limit cut this step short
};

class SafetyGuard {
 public:
  explicit SafetyGuard(const BarrettMapping& mapping);

  // One frame at time t (seconds, increasing): the mapped target (ignored when
  // not tracking), whether a hand was found, and the estimate's confidence.
  GuardedCommand Step(double t, bool hand, double confidence, const MotorCounts& target);

  // The robot's actual position, e.g. read back after (re)connecting: the next
  // commands move on from there at the speed limit rather than jump.
  void Reset(const MotorCounts& actual);
  const MotorCounts& last() const { return last_; }

 private:
  BarrettMapping mapping_;
  bool started_ = false;    // last_ is where the robot is
  bool have_time_ = false;  // last_t_ is the time of last_
  double last_t_ = 0;
  double lost_since_ = -1;  // < 0: tracking
  MotorCounts last_{};
};

}  // namespace handpose
