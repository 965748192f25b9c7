#include "ros_sink.h"

#include <algorithm>
#include <cmath>

#include "barrett_names.h"
#include "handpose/matcher/result_writer.h"

namespace handpose::ros_node {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

}  // namespace

RosSink::RosSink(ros::NodeHandle* node, const std::string& frame_id)
    : estimate_(node->advertise<String>("estimate", 100)),
      confidence_(node->advertise<Float32>("confidence", 100)),
      hand_joints_(node->advertise<JointState>("hand_joints", 100)),
      barrett_command_(node->advertise<JointState>("barrett_command", 100)),
      tf_(ros::NodeHandle().advertise<TFMessage>("/tf", 100)),
      frame_id_(frame_id) {}

uint32_t RosSink::FewestSubscribers() const {
  return std::min({estimate_.getNumSubscribers(), confidence_.getNumSubscribers(),
                   hand_joints_.getNumSubscribers(), barrett_command_.getNumSubscribers()});
}

void RosSink::Consume(FrameResult* r) {
  const Estimate& e = r->estimate;
  const ros::Time stamp = ros::Time::now();
  String line;
  line.data = ResultJsonLine(*r);
  estimate_.publish(line);
  Float32 confidence;
  confidence.data = e.hand ? e.confidence : 0.0f;
  confidence_.publish(confidence);
  if (r->robot) {
    JointState command;
    command.header.stamp = stamp;
    const BarrettJoints joints = JointsFromCounts(r->robot->command.counts);
    for (int f = 0; f < kBarrettFingers; ++f) {
      command.name.push_back(kBarrettCommandNames[f]);
      command.position.push_back(joints.fingers[f].inner_deg * kRadPerDeg);
    }
    command.name.push_back(kBarrettCommandNames[kSpread]);
    command.position.push_back(joints.spread_deg * kRadPerDeg);
    barrett_command_.publish(command);
  }
  if (!e.hand) return;
  JointState angles;
  angles.header.stamp = stamp;
  angles.header.frame_id = frame_id_;
  for (int d = 0; d < kNumDofs; ++d) {
    angles.name.push_back(DofTable()[d].name);
    angles.position.push_back(e.pose.deg[d] * kRadPerDeg);
  }
  hand_joints_.publish(angles);
  TFMessage frames;
  frames.transforms.resize(kNumMeshJoints);
  for (int k = 0; k < kNumMeshJoints; ++k) {
    auto& t = frames.transforms[k];
    t.header.stamp = stamp;
    t.header.frame_id = frame_id_;
    t.child_frame_id = frame_id_ + "/" + MeshJointNames()[k];
    t.transform.translation.x = r->joints[k].x();
    t.transform.translation.y = r->joints[k].y();
    t.transform.translation.z = r->joints[k].z();
    t.transform.rotation.w = 1;
  }
  tf_.publish(frames);
}

}  // namespace handpose::ros_node
