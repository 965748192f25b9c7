#include "handpose/matcher/temporal_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace handpose {
namespace {

TEST(PoseFilter, SmoothsJitterOfAStillHand) {
  PoseFilter filter;
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 5);
  double raw2 = 0, out2 = 0;
  for (int i = 0; i < 300; ++i) {
    HandPose p;
    p[Dof::kIndexPipFlexion] = 40 + noise(rng);
    const HandPose f = filter.Filter(p, i / 30.0);
    if (i < 30) continue;
    raw2 += std::pow(p[Dof::kIndexPipFlexion] - 40, 2);
    out2 += std::pow(f[Dof::kIndexPipFlexion] - 40, 2);
  }
  EXPECT_LT(std::sqrt(out2 / raw2), 0.5);  // jitter at least halved
}

TEST(PoseFilter, FollowsMotionWithABoundedLag) {
  // A ramp of 90 degrees a second at 30 frames a second: the steady-state lag of
  // the filtered angle behind the input, in seconds.
  PoseFilter filter;
  double lag = 0;
  for (int i = 0; i < 60; ++i) {
    const double t = i / 30.0;
    HandPose p;
    p[Dof::kIndexPipFlexion] = 90 * t;
    lag = (p[Dof::kIndexPipFlexion] - filter.Filter(p, t)[Dof::kIndexPipFlexion]) / 90;
  }
  EXPECT_GT(lag, 0);
  EXPECT_LT(lag, 0.06);  // under two frames
  FilterOptions off;
  off.enabled = false;
  PoseFilter none(off);
  HandPose p;
  p[Dof::kWristFlexion] = 33;
  EXPECT_EQ(none.Filter(p, 0.0).deg, p.deg);
  EXPECT_EQ(none.Filter(p, 1.0).deg, p.deg);
}

}  // namespace
}  // namespace handpose
