#include "handpose/hand/arm.h"

#include <gtest/gtest.h>

#include "test_paths.h"

namespace handpose {
namespace {

ArmPlacement Swung() {
  ArmPlacement arm;
  arm.rig_from_hand.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                               Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  arm.rig_from_hand.translation() = Eigen::Vector3d(0.02, -0.01, 0.03);
  arm.upper_arm_direction = Eigen::Vector3d(-0.5, -0.7, -0.3).normalized();
  return arm;
}

TEST(ArmTest, JointsFollowThePlacementAndTheSubjectsSize) {
  HandShape shape;
  shape.scale = 1.2;
  const ArmPlacement arm = Swung();
  const ArmJoints j = ArmJointsOf(arm, shape);
  EXPECT_TRUE(j.wrist.isApprox(arm.rig_from_hand.translation()));
  EXPECT_NEAR((j.elbow - j.wrist).norm(), HandModel::kForearmLength * 1.2, 1e-12);
  EXPECT_NEAR((j.shoulder - j.elbow).norm(), arm.upper_arm_length * 1.2, 1e-12);
  // The forearm is the hand frame's -Y, wherever the hand is.
  EXPECT_TRUE(j.wrist_vector.isApprox(arm.rig_from_hand.linear() * Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(j.elbow_vector.isApprox(arm.upper_arm_direction));
}

TEST(ArmTest, ForearmSwingTurnsTheForearmOntoTheDirectionWithoutTwist) {
  const Eigen::Vector3d forearm = Eigen::Vector3d(0.3, -0.9, 0.2).normalized();
  const Eigen::Quaterniond q = ForearmSwing(forearm);
  EXPECT_TRUE((q * Eigen::Vector3d(0, -1, 0)).isApprox(forearm));
  // The shortest arc: its axis is perpendicular to both directions.
  const Eigen::AngleAxisd aa(q);
  EXPECT_NEAR(aa.axis().dot(forearm), 0, 1e-9);
  EXPECT_NEAR(aa.axis().y(), 0, 1e-9);
}

TEST(ArmTest, PlaceArmMovesTheHandAndAddsAClosedUpperArm) {
  const HandModel model = HandModel::Load(test::MeshPath());
  PosedMesh hand, placed;
  model.Pose(HandPose{}, Handedness::kRight, &hand);
  placed = hand;
  const ArmPlacement arm = Swung();
  PlaceArm(arm, model.shape(), &placed);
  ASSERT_GT(placed.positions.size(), hand.positions.size());
  EXPECT_EQ(placed.positions.size(), placed.normals.size());
  for (size_t v = 0; v < hand.positions.size(); v += 97) {
    const Eigen::Vector3d want = arm.rig_from_hand * hand.positions[v].cast<double>();
    EXPECT_LT((placed.positions[v].cast<double>() - want).norm(), 1e-5);
  }
  for (const uint32_t i : placed.indices) ASSERT_LT(i, placed.positions.size());
  // Every added triangle faces out: its normal agrees with its vertices' (the
  // ball's poles make triangles of no area, which face nowhere).
  const size_t first = hand.indices.size();
  int facing_out = 0, triangles = 0;
  for (size_t t = first; t < placed.indices.size(); t += 3) {
    const auto& p = placed.positions;
    const uint32_t* i = &placed.indices[t];
    const Eigen::Vector3f n = (p[i[1]] - p[i[0]]).cross(p[i[2]] - p[i[0]]);
    if (n.norm() < 1e-9f) continue;
    ++triangles;
    facing_out += n.dot(placed.normals[i[0]] + placed.normals[i[1]] + placed.normals[i[2]]) > 0;
  }
  EXPECT_GT(triangles, 100);
  EXPECT_EQ(facing_out, triangles);
}

}  // namespace
}  // namespace handpose
