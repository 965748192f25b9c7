#include "handpose/robot/safety_guard.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handpose {
namespace {

BarrettMapping Mapping(bool open_when_lost) {
  BarrettMapping m;
  m.fingers[kF1].counts = {500, 15000};
  m.safety.max_finger_speed = 10000;  // counts per second
  m.safety.watchdog_timeout_s = 0.5;
  m.safety.min_confidence = 0.2;
  m.safety.open_when_lost = open_when_lost;
  return m;
}

TEST(SafetyGuardTest, ClampsToTheJointLimits) {
  SafetyGuard g(Mapping(false));
  const GuardedCommand c = g.Step(0, true, 1, {20000, 20000, -5, 99999});
  EXPECT_EQ(c.counts, (MotorCounts{15000, 17500, 0, 3150}));
}

TEST(SafetyGuardTest, LimitsTheJointSpeed) {
  SafetyGuard g(Mapping(false));
  g.Reset({1000, 0, 0, 0});
  const GuardedCommand c = g.Step(0.1, true, 1, {15000, 0, 0, 0});
  EXPECT_EQ(c.counts[kF1], 1000);  // the first step after a reset has no elapsed time
  const GuardedCommand d = g.Step(0.2, true, 1, {15000, 0, 0, 0});
  EXPECT_TRUE(d.limited);
  EXPECT_EQ(d.counts[kF1], 2000);  // 10,000 counts/s for 0.1 s
}

// 3150 counts/s over a frame at 30 frames/s is 105 counts: the same with the
// frame times rounded to nanoseconds (a ROS stamp) as with exact ones.
TEST(SafetyGuardTest, SpeedLimitIsTheSameForTimesRoundedToNanoseconds) {
  BarrettMapping m = Mapping(false);
  m.safety.max_spread_speed = 3150;
  for (const long long frame : {1, 46, 299}) {
    MotorCounts step{};
    for (const bool rounded : {false, true}) {
      SafetyGuard g(m);
      g.Reset({500, 0, 0, 0});
      const auto time = [&](long long f) {
        const double t = f / 30.0;
        return rounded ? std::round(t * 1e9) / 1e9 : t;
      };
      g.Step(time(frame - 1), true, 1, {500, 0, 0, 0});
      const GuardedCommand c = g.Step(time(frame), true, 1, {500, 0, 0, 3150});
      if (!rounded) step = c.counts;
      EXPECT_EQ(c.counts[kSpread], 105) << frame << (rounded ? " rounded" : "");
      EXPECT_EQ(c.counts, step) << frame;
    }
  }
}

TEST(SafetyGuardTest, WatchdogHoldsWhenTrackingIsLost) {
  SafetyGuard g(Mapping(false));
  g.Step(0, true, 1, {8000, 8000, 8000, 100});
  g.Step(2, true, 1, {8000, 8000, 8000, 100});
  EXPECT_EQ(g.Step(2.1, false, 0, {}).state, SafetyState::kHolding);
  EXPECT_EQ(g.Step(2.3, true, 0.1, {0, 0, 0, 0}).state, SafetyState::kHolding);  // too uncertain
  const GuardedCommand c = g.Step(2.7, false, 0, {});
  EXPECT_EQ(c.state, SafetyState::kWatchdog);
  EXPECT_EQ(c.counts, (MotorCounts{8000, 8000, 8000, 100}));
  EXPECT_EQ(g.Step(2.8, true, 0.9, {9000, 8000, 8000, 100}).state, SafetyState::kTracking);
}

TEST(SafetyGuardTest, WatchdogCanOpenTheHandAtTheSpeedLimit) {
  SafetyGuard g(Mapping(true));
  g.Step(0, true, 1, {8000, 8000, 8000, 100});
  g.Step(2, true, 1, {8000, 8000, 8000, 100});
  g.Step(2.1, false, 0, {});
  GuardedCommand c = g.Step(2.6, false, 0, {});
  EXPECT_EQ(c.state, SafetyState::kWatchdog);
  EXPECT_EQ(c.counts[kF1], 3000);  // opening at 10,000 counts/s for 0.5 s
  c = g.Step(3.6, false, 0, {});
  EXPECT_EQ(c.counts, (MotorCounts{500, 0, 0, 100}));  // open as far as the limits allow
}

}  // namespace
}  // namespace handpose
