#include "handpose/barrett/barrett_hand.h"

#include <gtest/gtest.h>

#include "handpose/barrett/barrett_protocol.h"

namespace handpose {
namespace {

TEST(BarrettHandTest, EncoderCountsFollowEquation16) {
  // 17,500 counts close a finger 140 degrees past its 2.46 degree offset, the
  // outer link a third as far; 3,150 spread counts are 180 degrees.
  const BarrettJoints j = JointsFromCounts({17500, 0, 8750, 3150});
  EXPECT_NEAR(j.fingers[0].inner_deg, 142.46, 1e-9);
  EXPECT_NEAR(j.fingers[0].outer_deg, 50 + 46.667, 1e-3);
  EXPECT_NEAR(j.fingers[1].inner_deg, 2.46, 1e-9);
  EXPECT_NEAR(j.fingers[2].inner_deg, 72.46, 1e-9);
  EXPECT_NEAR(j.spread_deg, 180, 1e-9);
  for (int q : {0, 1, 4321, 17500}) EXPECT_EQ(CountsFromInnerDeg(InnerDegFromCounts(q)), q);
  EXPECT_EQ(CountsFromInnerDeg(300), 17500);  // clamped to the motor's range
  EXPECT_EQ(CountsFromSpreadDeg(-5), 0);
}

TEST(BarrettHandTest, InverseKinematicsInvertsForwardKinematics) {
  for (double t1 : {-150.0, -30.0, 0.0, 45.0, 170.0}) {
    for (double t2 : {5.0, 40.0, 100.0, 140.0}) {
      for (double t3 : {10.0, 50.0, 95.0}) {
        const Eigen::Vector3d p = FingertipPosition(t1, t2, t3);
        const FingerIk ik = FingertipIk(p);
        ASSERT_TRUE(ik.reachable);
        EXPECT_LT((FingertipPosition(ik.theta1_deg, ik.theta2_deg, ik.theta3_deg) - p).norm(), 1e-6)
            << t1 << " " << t2 << " " << t3;
      }
    }
  }
  EXPECT_FALSE(FingertipIk({500, 0, 0}).reachable);
}

TEST(BarrettHandTest, NearestCountsRecoverAPointOnTheCoupledCurve) {
  const FingerCurve curve;
  for (int q : {0, 3000, 9000, 17500}) {
    const BarrettJoints j = JointsFromCounts({q, 0, 0, 0});
    const Eigen::Vector3d p = FingertipPosition(0, j.fingers[0].inner_deg, j.fingers[0].outer_deg);
    EXPECT_NEAR(curve.Nearest({p.x(), p.z()}), q, 2);
    EXPECT_LT((curve.Tip(q) - Eigen::Vector2d(p.x(), p.z())).norm(), 1e-9);
  }
}

TEST(BarrettProtocolTest, ParsesPrefixesVerbsAndArguments) {
  int error = 0;
  auto c = ParseBarrettCommand("GHOME", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, "HOME");
  EXPECT_TRUE(c->motors[kF1] && c->motors[kF2] && c->motors[kF3] && !c->motors[kSpread]);
  c = ParseBarrettCommand("1m 5000", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, "M");
  EXPECT_TRUE(c->motors[kF1] && !c->motors[kF2]);
  EXPECT_EQ(c->args, std::vector<std::string>{"5000"});
  c = ParseBarrettCommand("SIO 100", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, "IO");
  EXPECT_TRUE(c->motors[kSpread] && !c->motors[kF1]);
  c = ParseBarrettCommand("FGET P", &error);
  ASSERT_TRUE(c);
  EXPECT_FALSE(c->prefixed);
  EXPECT_FALSE(ParseBarrettCommand("XM 3", &error));
  EXPECT_EQ(error, kErrBadPrefix);
  EXPECT_FALSE(ParseBarrettCommand("HELLO", &error));
  EXPECT_EQ(error, kErrUnknownCommand);
  EXPECT_EQ(DescribeBarrettError(kErrNotInitialised | kErrOutOfRange),
            "out of range; hand not initialised (HI first)");
  EXPECT_EQ(BarrettPrefix({true, true, true, false}), "G");
  EXPECT_EQ(BarrettPrefix({false, true, false, true}), "2S");
}

}  // namespace
}  // namespace handpose
