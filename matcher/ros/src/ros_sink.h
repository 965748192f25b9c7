// The pipeline's results as ROS messages: a sink like the results writer, so
// that the node publishes exactly what handmatch run writes.
#pragma once

#include <string>

#include "handpose/matcher/pipeline.h"
#include "ros_messages.h"

namespace handpose::ros_node {

// Topics, under the node's private namespace:
//   ~estimate         std_msgs/String         handmatch run's JSON line, every frame pair
//   ~confidence       std_msgs/Float32        every frame pair (0 without a hand)
//   ~hand_joints      sensor_msgs/JointState  the 21 angles (radians, DOF names), with a hand
//   ~barrett_command  sensor_msgs/JointState  F1, F2, F3 inner and spread (radians): the
//                                             safety guard's command, every frame pair
// and on /tf (tf2_msgs/TFMessage): frame_id -> frame_id/<joint> for the 25
// joints (metres, identity rotations), with a hand.
class RosSink : public FrameSink {
 public:
  RosSink(ros::NodeHandle* private_node, const std::string& frame_id);
  void Consume(FrameResult* result) override;
  // The publishers' subscriber counts, least first (to wait for recorders).
  uint32_t FewestSubscribers() const;

 private:
  ros::Publisher estimate_, confidence_, hand_joints_, barrett_command_, tf_;
  std::string frame_id_;
};

}  // namespace handpose::ros_node
