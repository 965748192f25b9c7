#include "handpose/hand/hand_pose.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(HandPose, TableHas18FingerAnd3WristDofsWithValidRanges) {
  const auto& table = DofTable();
  EXPECT_EQ(table.size(), 21u);
  for (const DofInfo& d : table) {
    EXPECT_LT(d.min_deg, d.max_deg) << d.name;
    EXPECT_LE(d.min_deg, 0) << d.name << ": 0 (the rest pose) must be in range";
    EXPECT_GE(d.max_deg, 0) << d.name;
    EXPECT_EQ(DofIndex(d.name), &d - table.data());
  }
  EXPECT_STREQ(table[kNumFingerDofs].name, "wrist_flexion");
}

TEST(HandPose, ParseRoundTripsAndRejectsBadInput) {
  const HandPose p = HandPose::Parse("index_pip_flexion=45, wrist_flexion=-12.5");
  EXPECT_DOUBLE_EQ(p[Dof::kIndexPipFlexion], 45);
  EXPECT_DOUBLE_EQ(p[Dof::kWristFlexion], -12.5);
  EXPECT_DOUBLE_EQ(p[Dof::kThumbCmFlexion], 0);
  EXPECT_EQ(HandPose::Parse(p.ToString()).deg, p.deg);
  EXPECT_THROW(HandPose::Parse("index_pop=3"), InputError);
  EXPECT_THROW(HandPose::Parse("index_pip_flexion=abc"), InputError);
  EXPECT_THROW(HandPose::Parse("index_pip_flexion"), InputError);
}

TEST(HandPose, ClampedStaysInRange) {
  HandPose p;
  p[Dof::kIndexPipFlexion] = 500;
  p[Dof::kForearmRotation] = -500;
  const HandPose c = p.Clamped();
  EXPECT_DOUBLE_EQ(c[Dof::kIndexPipFlexion], DofTable()[6].max_deg);
  EXPECT_DOUBLE_EQ(c[Dof::kForearmRotation], DofTable()[20].min_deg);
}

}  // namespace
}  // namespace handpose
