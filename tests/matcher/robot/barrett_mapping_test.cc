#include "handpose/robot/barrett_mapping.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/robot/hand_to_barrett.h"
#include "test_paths.h"

namespace handpose {
namespace {

std::string ModelsDir() { return HANDPOSE_MODELS_DIR; }

std::string ErrorOf(const std::string& yaml) {
  try {
    BarrettMapping::Parse(yaml, "m.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BarrettMappingTest, BundledMappingsLoad) {
  EXPECT_EQ(BarrettMapping::Load(ModelsDir() + "/robots/bh8_fingertip.yaml").mode,
            MappingMode::kFingertip);
  const BarrettMapping d = BarrettMapping::Load(ModelsDir() + "/robots/bh8_direct.yaml");
  EXPECT_EQ(d.mode, MappingMode::kDirect);
  EXPECT_EQ(d.fingers[kF3].human, Finger::kThumb);
}

TEST(BarrettMappingTest, BadFilesNameTheKey) {
  const std::string head = "format: handpose-robot-mapping\nversion: 1\n";
  EXPECT_NE(ErrorOf("format: x\nversion: 1\n").find("not a robot mapping"), std::string::npos);
  EXPECT_NE(ErrorOf("format: handpose-robot-mapping\nversion: 7\n").find("unsupported version"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(head + "mode: telepathy\n"), "m.yaml:3: mode: must be fingertip or direct");
  EXPECT_NE(ErrorOf(head + "fingers:\n  F1: {human: toe}\n").find("fingers.F1.human"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "fingers:\n  F1: {human: middle}\n").find("already drives"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "fingers:\n  F2: {counts: [0, 20000]}\n").find("fingers.F2.counts"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "safety:\n  watchdog_timeout_s: 0\n").find("watchdog_timeout_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "colour: blue\n").find("colour: unknown key"), std::string::npos);
}

class HandToBarrettTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HandToBarrettTest, AFistClosesAndAnOpenHandOpens) {
  const HandModel model = HandModel::Load(test::MeshPath());
  const BarrettMapping mapping = BarrettMapping::Load(ModelsDir() + "/robots/" + GetParam());
  const HandToBarrett map(mapping, model, Handedness::kRight);
  const HandPose open{};
  const HandPose fist = HandPose::Parse(
      "index_mcp_flexion=85,index_pip_flexion=100,middle_mcp_flexion=85,middle_pip_flexion=100,"
      "thumb_cm_flexion=40,thumb_mcp_flexion=50,thumb_ip_flexion=60,thumb_opposition=30",
      "fist");
  const BarrettTarget o = map.Map(open, model.JointPositions(open, Handedness::kRight));
  const BarrettTarget f = map.Map(fist, model.JointPositions(fist, Handedness::kRight));
  for (int m = 0; m < kBarrettFingers; ++m) {
    EXPECT_LT(o.counts[m], 2000) << "finger " << m;
    EXPECT_GT(f.counts[m], o.counts[m] + 4000) << "finger " << m;
    EXPECT_LE(f.counts[m], mapping.fingers[m].counts.max);
  }
  // The left hand is the mirror image: the same pose maps to the same motors.
  const BarrettTarget l = HandToBarrett(mapping, model, Handedness::kLeft)
                              .Map(fist, model.JointPositions(fist, Handedness::kLeft));
  for (int m = 0; m < kBarrettMotors; ++m) EXPECT_NEAR(l.counts[m], f.counts[m], 60);
}

TEST(HandToBarrettSpreadTest, SpreadFollowsItsSource) {
  const HandModel model = HandModel::Load(test::MeshPath());
  BarrettMapping m;
  HandPose pose = HandPose::Parse("index_spread=10,middle_spread=-5", "spread");
  const auto joints = model.JointPositions(pose, Handedness::kRight);
  m.spread.source = SpreadSource::kHumanSpread;
  m.spread.scale = 3;
  // 3 x (10 - (-5)) = 45 degrees at 17.5 counts a degree.
  EXPECT_EQ(HandToBarrett(m, model, Handedness::kRight).Map(pose, joints).counts[kSpread], 788);
  m.spread.source = SpreadSource::kFixed;
  m.spread.fixed_deg = 60;
  EXPECT_EQ(HandToBarrett(m, model, Handedness::kRight).Map(pose, joints).counts[kSpread], 1050);
  // From the fingertips (eq. 18's theta1): index and middle tips apart open the spread.
  m.spread.source = SpreadSource::kFingertips;
  const BarrettTarget apart = HandToBarrett(m, model, Handedness::kRight).Map(pose, joints);
  const HandPose together{};
  const BarrettTarget closed =
      HandToBarrett(m, model, Handedness::kRight)
          .Map(together, model.JointPositions(together, Handedness::kRight));
  EXPECT_GT(apart.counts[kSpread], closed.counts[kSpread] + 200);
}

INSTANTIATE_TEST_SUITE_P(BundledMappings, HandToBarrettTest,
                         ::testing::Values("bh8_fingertip.yaml", "bh8_direct.yaml"));

}  // namespace
}  // namespace handpose
