#include "handpose/robot/safety_guard.h"

#include <algorithm>
#include <cmath>

namespace handpose {
namespace {

// Counts: far above the rounding of times to nanoseconds at the fastest speed,
// far below a count.
constexpr double kCountSlack = 1e-3;

}  // namespace

const char* SafetyStateName(SafetyState s) {
  switch (s) {
    case SafetyState::kTracking:
      return "tracking";
    case SafetyState::kHolding:
      return "holding";
    case SafetyState::kWatchdog:
      return "watchdog";
  }
  return "?";
}

SafetyGuard::SafetyGuard(const BarrettMapping& mapping) : mapping_(mapping) {
  for (int m = 0; m < kBarrettMotors; ++m) last_[m] = mapping_.Range(m).min;
}

void SafetyGuard::Reset(const MotorCounts& actual) {
  last_ = actual;
  started_ = true;
  have_time_ = false;  // the next step moves on from here, not from an old time
}

GuardedCommand SafetyGuard::Step(double t, bool hand, double confidence,
                                 const MotorCounts& target) {
  const SafetyOptions& s = mapping_.safety;
  const double dt = have_time_ ? std::max(0.0, t - last_t_) : 0.0;
  const bool tracking = hand && confidence >= s.min_confidence;
  GuardedCommand out;
  MotorCounts want = target;
  if (tracking) {
    lost_since_ = -1;
  } else {
    if (lost_since_ < 0) lost_since_ = t;
    const bool fired = t - lost_since_ >= s.watchdog_timeout_s;
    out.state = fired ? SafetyState::kWatchdog : SafetyState::kHolding;
    want = last_;
    if (fired && s.open_when_lost) {
      for (int m = 0; m < kBarrettFingers; ++m) want[m] = mapping_.Range(m).min;
    }
  }
  for (int m = 0; m < kBarrettMotors; ++m) {
    const CountRange r = mapping_.Range(m);
    const int clamped = std::clamp(want[m], r.min, r.max);
    if (!started_) {
      // The first command: where the robot is is unknown until read back (Reset);
      // nothing to limit against.
      out.counts[m] = clamped;
      continue;
    }
    const double speed = m == kSpread ? s.max_spread_speed : s.max_finger_speed;
    // Timestamps come rounded (a ROS stamp to the nanosecond, a clip's frame
    // time from its index): a step that is a whole number of counts at 30
    // frames a second must not lose one to that rounding, or two front ends
    // of the same clip command different counts.
    const int step = static_cast<int>(std::floor(speed * dt + kCountSlack));
    const int delta = std::clamp(clamped - last_[m], -step, step);
    if (delta != clamped - last_[m]) out.limited = true;
    out.counts[m] = last_[m] + delta;
  }
  last_ = out.counts;
  last_t_ = t;
  started_ = have_time_ = true;
  return out;
}

}  // namespace handpose
