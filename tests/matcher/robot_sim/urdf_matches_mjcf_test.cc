// The BH8's two models, the URDF (RViz, ROS) and the MJCF (handrobot-sim), are
// one hand: for random joint angles within the ranges, both put every fingertip
// at the same place in the hand frame, and they name the same joints with the
// same ranges.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>

#include "test_paths.h"

namespace handpose {
namespace {

const std::string kRobots = std::string(HANDPOSE_MODELS_DIR) + "/robots/";
constexpr const char* kJoints[] = {"f1_spread", "f1_inner", "f1_outer", "f2_spread",
                                   "f2_inner",  "f2_outer", "f3_inner", "f3_outer"};

Eigen::Isometry3d IsometryOf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
  return t;
}

// Forward kinematics of the URDF: the link's frame in the root's.
Eigen::Isometry3d UrdfLinkPose(const urdf::ModelInterface& model, const std::string& link,
                               const std::map<std::string, double>& q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (urdf::LinkConstSharedPtr l = model.getLink(link); l->parent_joint; l = l->getParent()) {
    const urdf::Joint& j = *l->parent_joint;
    Eigen::Isometry3d step = IsometryOf(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE) {
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      step.rotate(Eigen::AngleAxisd(q.at(j.name), axis.normalized()));
    }
    pose = step * pose;
  }
  return pose;
}

struct Models {
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(kRobots + "barrett_bh8.urdf");
  mjModel* mj = nullptr;
  mjData* data = nullptr;
  Models() {
    char error[1000] = "";
    mj = mj_loadXML((kRobots + "barrett_bh8.xml").c_str(), nullptr, error, sizeof(error));
    EXPECT_NE(mj, nullptr) << error;
    if (mj != nullptr) data = mj_makeData(mj);
  }
  ~Models() {
    if (data != nullptr) mj_deleteData(data);
    if (mj != nullptr) mj_deleteModel(mj);
  }
  int Joint(const char* name) const { return mj_name2id(mj, mjOBJ_JOINT, name); }
};

TEST(BarrettUrdf, NamesTheMjcfJointsWithTheirRanges) {
  Models m;
  ASSERT_TRUE(m.urdf && m.mj);
  for (const char* name : kJoints) {
    const urdf::JointConstSharedPtr j = m.urdf->getJoint(name);
    ASSERT_TRUE(j && j->limits) << name;
    const int id = m.Joint(name);
    ASSERT_GE(id, 0) << name;
    EXPECT_NEAR(j->limits->lower, m.mj->jnt_range[2 * id], 1e-5) << name;
    EXPECT_NEAR(j->limits->upper, m.mj->jnt_range[2 * id + 1], 1e-5) << name;
  }
}

TEST(BarrettUrdf, PutsTheFingertipsWhereTheMjcfDoes) {
  Models m;
  ASSERT_TRUE(m.urdf && m.mj);
  const int hand = mj_name2id(m.mj, mjOBJ_BODY, "hand");
  std::mt19937 random(7);
  double worst_m = 0;
  Eigen::AlignedBox3d f1_tips;
  for (int trial = 0; trial < 50; ++trial) {
    std::map<std::string, double> q;
    for (const char* name : kJoints) {
      const int id = m.Joint(name);
      std::uniform_real_distribution<double> in_range(m.mj->jnt_range[2 * id],
                                                      m.mj->jnt_range[2 * id + 1]);
      q[name] = in_range(random);
      m.data->qpos[m.mj->jnt_qposadr[id]] = q[name];
    }
    mj_kinematics(m.mj, m.data);
    const Eigen::Vector3d hand_pos(m.data->xpos + 3 * hand);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> hand_rot(m.data->xmat + 9 * hand);
    for (const char* finger : {"f1", "f2", "f3"}) {
      const std::string tip = std::string(finger) + "_tip";
      const int site = mj_name2id(m.mj, mjOBJ_SITE, tip.c_str());
      ASSERT_GE(site, 0) << tip;
      const Eigen::Vector3d mjcf =
          hand_rot.transpose() * (Eigen::Vector3d(m.data->site_xpos + 3 * site) - hand_pos);
      const Eigen::Vector3d urdf = UrdfLinkPose(*m.urdf, tip, q).translation();
      worst_m = std::max(worst_m, (mjcf - urdf).norm());
      if (tip == "f1_tip") f1_tips.extend(urdf);
      EXPECT_LT((mjcf - urdf).norm(), 1e-5) << tip << " trial " << trial << ": MJCF "
                                            << mjcf.transpose() << ", URDF " << urdf.transpose();
    }
  }
  EXPECT_LT(worst_m, 1e-5);
  // The fingertips moved over the trials (two models that both ignored the
  // joints would agree too).
  EXPECT_GT(f1_tips.sizes().minCoeff(), 0.03);
}

}  // namespace
}  // namespace handpose
