#include "handpose/hand/hand_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

enum J {
  kWrist = 0,
  kThumbTip = 4,
  kIndexMcp = 6,
  kIndexTip = 9,
  kMiddleMcp = 11,
  kMiddleTip = 14,
  kRingTip = 19,
  kLittleMcp = 21,
  kLittleTip = 24
};

class HandModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new HandModel(HandModel::Load(test::MeshPath())); }
  static void TearDownTestSuite() { delete model_; }
  static std::array<Eigen::Vector3d, kNumMeshJoints> Joints(const std::string& pose) {
    return model_->JointPositions(HandPose::Parse(pose), Handedness::kRight);
  }
  static HandModel* model_;
};
HandModel* HandModelTest::model_ = nullptr;

TEST_F(HandModelTest, RestPoseDefinesTheHandFrame) {
  const auto j = Joints("");
  EXPECT_LT(j[kWrist].norm(), 1e-9);
  EXPECT_NEAR(j[kMiddleMcp].normalized().y(), 1.0, 1e-9);  // +Y towards the middle MCP
  EXPECT_GT(j[kIndexMcp].x(), j[kLittleMcp].x());          // +X radial
  EXPECT_GT(j[kThumbTip].x(), j[kIndexMcp].x());           // the thumb is on the radial side
  const double length = (j[kMiddleTip] - j[kWrist]).norm();
  EXPECT_GT(length, 0.15);  // a real hand: wrist to middle tip 17-20 cm
  EXPECT_LT(length, 0.22);
  EXPECT_EQ(model_->num_vertices() > 1360, true);  // the mesh plus the forearm
}

TEST_F(HandModelTest, FlexionCurlsTowardsThePalm) {
  const auto rest = Joints("");
  const auto bent = Joints("index_mcp_flexion=90");
  EXPECT_GT(bent[kIndexTip].z() - rest[kIndexTip].z(), 0.05);  // +Z is out of the palm
  EXPECT_LT(bent[kIndexTip].y(), rest[kIndexTip].y() - 0.03);
  // Other fingers stay.
  EXPECT_LT((bent[kMiddleTip] - rest[kMiddleTip]).norm(), 1e-9);
  const auto pip = Joints("middle_pip_flexion=90");
  EXPECT_GT(pip[kMiddleTip].z() - rest[kMiddleTip].z(), 0.03);
  // The thumb lies in front of the palm: its MCP and IP flex across it, ulnarly.
  const auto thumb = Joints("thumb_mcp_flexion=50,thumb_ip_flexion=60");
  EXPECT_LT(thumb[kThumbTip].x(), rest[kThumbTip].x() - 0.03);
  const auto cm = Joints("thumb_cm_flexion=40");
  EXPECT_LT(cm[kThumbTip].x(), rest[kThumbTip].x() - 0.01);  // across the palm, ulnarly
  const auto arch = Joints("palm_arch=30");
  EXPECT_GT(arch[kLittleTip].z() - rest[kLittleTip].z(), 0.01);
}

TEST_F(HandModelTest, SpreadMovesFingersApart) {
  const auto rest = Joints("");
  EXPECT_GT(Joints("index_spread=20")[kIndexTip].x(), rest[kIndexTip].x() + 0.015);
  EXPECT_GT(Joints("middle_spread=15")[kMiddleTip].x(), rest[kMiddleTip].x() + 0.01);
  EXPECT_LT(Joints("ring_spread=20")[kRingTip].x(), rest[kRingTip].x() - 0.01);
  EXPECT_LT(Joints("little_spread=30")[kLittleTip].x(), rest[kLittleTip].x() - 0.01);
}

TEST_F(HandModelTest, WristAndForearm) {
  const auto rest = Joints("");
  EXPECT_GT(Joints("wrist_flexion=60")[kMiddleTip].z(), rest[kMiddleTip].z() + 0.1);
  EXPECT_LT(Joints("wrist_deviation=30")[kMiddleTip].x(), rest[kMiddleTip].x() - 0.05);  // ulnar
  // Forearm rotation turns the palm (+Z) towards the little-finger side (-X): the
  // radial index MCP swings to +Z.
  const auto turned = Joints("forearm_rotation=90");
  EXPECT_NEAR(turned[kIndexMcp].z(), rest[kIndexMcp].x(), 0.002);
  EXPECT_NEAR(turned[kWrist].norm(), 0, 1e-9);
}

TEST_F(HandModelTest, BonesAreRigidUnderAnyPose) {
  const auto rest = Joints("");
  const auto posed = Joints(
      "index_mcp_flexion=70,index_pip_flexion=90,thumb_cm_abduction=30,thumb_opposition=30,"
      "wrist_flexion=-40,forearm_rotation=60,little_spread=20,palm_arch=20");
  const int parents[] = {-1, 0,  1, 2,  3,  0,  5,  6, 7,  8,  0,  10, 11,
                         12, 13, 0, 15, 16, 17, 18, 0, 20, 21, 22, 23};
  for (int j = 1; j < kNumMeshJoints; ++j) {
    const double a = (rest[j] - rest[parents[j]]).norm();
    const double b = (posed[j] - posed[parents[j]]).norm();
    EXPECT_NEAR(a, b, 1e-6) << MeshJointNames()[j];  // float node transforms
  }
}

TEST_F(HandModelTest, SkinFollowsTheBones) {
  const HandPose pose =
      HandPose::Parse("index_mcp_flexion=80,index_pip_flexion=60,wrist_flexion=30");
  PosedMesh rest_mesh, posed_mesh;
  model_->Pose(HandPose{}, Handedness::kRight, &rest_mesh);
  model_->Pose(pose, Handedness::kRight, &posed_mesh);
  const auto rest = Joints("");
  const auto posed = model_->JointPositions(pose, Handedness::kRight);
  // The vertex nearest the index tip at rest stays near it when posed.
  size_t nearest = 0;
  for (size_t v = 0; v < rest_mesh.positions.size(); ++v) {
    if ((rest_mesh.positions[v].cast<double>() - rest[kIndexTip]).norm() <
        (rest_mesh.positions[nearest].cast<double>() - rest[kIndexTip]).norm()) {
      nearest = v;
    }
  }
  const double before = (rest_mesh.positions[nearest].cast<double>() - rest[kIndexTip]).norm();
  const double after = (posed_mesh.positions[nearest].cast<double>() - posed[kIndexTip]).norm();
  EXPECT_NEAR(before, after, 0.003);
}

// What the fit relies on to draw only a moved part anew: the vertices a DOF
// is said not to move stay bit for bit, and the ones it is said to move do move.
TEST_F(HandModelTest, VerticesMovedByTellWhatADofMoves) {
  const HandPose base =
      HandPose::Parse("index_mcp_flexion=30,thumb_cm_abduction=20,wrist_flexion=10");
  PosedMesh before, after;
  model_->Pose(base, Handedness::kRight, &before);
  for (int d = 0; d < kNumDofs; ++d) {
    const std::vector<bool> moved = model_->VerticesMovedBy(static_cast<Dof>(d));
    ASSERT_EQ(moved.size(), before.positions.size());
    HandPose turned = base;
    turned.deg[d] += base.deg[d] > 0 ? -7 : 7;
    model_->Pose(turned, Handedness::kRight, &after);
    int flagged = 0, stayed = 0, shifted = 0;
    for (size_t v = 0; v < moved.size(); ++v) {
      const bool same = after.positions[v] == before.positions[v];
      if (moved[v]) {
        ++flagged;
        shifted += !same;
      } else {
        stayed += same;
      }
    }
    const char* name = DofTable()[d].name;
    EXPECT_EQ(stayed, static_cast<int>(moved.size()) - flagged) << name;
    EXPECT_GT(flagged, 20) << name;
    EXPECT_GT(shifted, flagged * 0.9) << name;  // a few lie on the joint's axis
  }
  // A finger's flexion leaves the other fingers and the forearm alone; the wrist's moves the hand.
  const std::vector<bool> index = model_->VerticesMovedBy(Dof::kIndexPipFlexion);
  const std::vector<bool> wrist = model_->VerticesMovedBy(Dof::kWristFlexion);
  const int n_index = static_cast<int>(std::count(index.begin(), index.end(), true));
  const int n_wrist = static_cast<int>(std::count(wrist.begin(), wrist.end(), true));
  EXPECT_LT(n_index, static_cast<int>(index.size()) / 5);
  EXPECT_GT(n_wrist, static_cast<int>(wrist.size()) / 2);
  EXPECT_LT(n_wrist, static_cast<int>(wrist.size()));
}

TEST_F(HandModelTest, PosePositionsRedoesTheListedVerticesAsPoseDoes) {
  const HandPose from = HandPose::Parse("index_mcp_flexion=30,thumb_ip_flexion=20");
  const HandPose to = HandPose::Parse("index_mcp_flexion=45,thumb_ip_flexion=20,index_spread=5");
  for (const Handedness hand : {Handedness::kRight, Handedness::kLeft}) {
    PosedMesh whole, part;
    model_->Pose(to, hand, &whole);
    model_->Pose(from, hand, &part);
    std::vector<uint32_t> listed;
    const std::vector<bool> moved = model_->VerticesMovedBy(Dof::kIndexMcpFlexion);
    for (size_t v = 0; v < moved.size(); ++v) {
      if (moved[v]) listed.push_back(static_cast<uint32_t>(v));
    }
    const std::vector<Eigen::Vector3f> before = part.positions;
    model_->PosePositions(to, hand, listed, &part);
    int changed = 0;
    for (size_t v = 0; v < moved.size(); ++v) {
      ASSERT_EQ(part.positions[v], whole.positions[v]) << "vertex " << v;
      changed += part.positions[v] != before[v];
    }
    EXPECT_GT(changed, 20);  // the listed vertices were redone, the others were already right
  }
}

TEST_F(HandModelTest, LeftHandIsTheMirrorImage) {
  const HandPose pose =
      HandPose::Parse("thumb_cm_flexion=20,ring_pip_flexion=50,wrist_deviation=10");
  const auto right = model_->JointPositions(pose, Handedness::kRight);
  const auto left = model_->JointPositions(pose, Handedness::kLeft);
  for (int j = 0; j < kNumMeshJoints; ++j) {
    EXPECT_NEAR(left[j].x(), -right[j].x(), 1e-12);
    EXPECT_NEAR(left[j].y(), right[j].y(), 1e-12);
  }
  PosedMesh r, l;
  model_->Pose(pose, Handedness::kRight, &r);
  model_->Pose(pose, Handedness::kLeft, &l);
  EXPECT_FLOAT_EQ(l.positions[100].x(), -r.positions[100].x());
  EXPECT_EQ(l.indices[1], r.indices[2]);  // winding flipped, so culling keeps the outside
}

TEST(HandShapeTest, ScalesTheSubject) {
  HandShape big;
  big.scale = 1.15;
  big.finger_length = 1.1;
  const HandModel base = HandModel::Load(test::MeshPath());
  const HandModel large = HandModel::Load(test::MeshPath(), big);
  const auto a = base.JointPositions(HandPose{}, Handedness::kRight);
  const auto b = large.JointPositions(HandPose{}, Handedness::kRight);
  const double finger_a = (a[kIndexTip] - a[kIndexMcp]).norm();
  const double finger_b = (b[kIndexTip] - b[kIndexMcp]).norm();
  EXPECT_NEAR(finger_b / finger_a, 1.15 * 1.1, 1e-6);
  const double palm_a = (a[kIndexMcp] - a[kWrist]).norm();
  const double palm_b = (b[kIndexMcp] - b[kWrist]).norm();
  EXPECT_NEAR(palm_b / palm_a, 1.15, 1e-6);
  HandShape bad;
  bad.finger_thickness = 0;
  EXPECT_THROW(HandModel::Load(test::MeshPath(), bad), InputError);
}

TEST(HandModelLoad, BadFilesAreClearErrors) {
  try {
    HandModel::Load("/nonexistent/hand.glb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.glb"), std::string::npos);
  }
  const std::string garbage = test::TempPath("garbage.glb");
  std::ofstream(garbage) << "this is not a mesh";
  EXPECT_THROW(HandModel::Load(garbage), InputError);
  const std::string obj = test::TempPath("triangle.obj");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  try {
    HandModel::Load(obj);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no skinned mesh"), std::string::npos);
  }
}

}  // namespace
}  // namespace handpose
