// The ROS message types the nodes use, on an allocator that still has
// `rebind`: ROS 1's generated headers name ContainerAllocator::rebind, which
// std::allocator lost in C++20 (the project's language), so the std::allocator
// instances (sensor_msgs::JointState and the like) do not compile here. The
// wire format does not depend on the allocator.
#pragma once

#include <memory>

namespace handpose::ros_node {

template <class T>
struct RosAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = RosAllocator<U>;
  };
  RosAllocator() = default;
  template <class U>
  RosAllocator(const RosAllocator<U>&) {}
};

}  // namespace handpose::ros_node

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

namespace handpose::ros_node {

using Image = sensor_msgs::Image_<RosAllocator<void>>;
using JointState = sensor_msgs::JointState_<RosAllocator<void>>;
using Float32 = std_msgs::Float32_<RosAllocator<void>>;
using String = std_msgs::String_<RosAllocator<void>>;
using TFMessage = tf2_msgs::TFMessage_<RosAllocator<void>>;
using ImagePtr = boost::shared_ptr<const Image>;
using JointStatePtr = boost::shared_ptr<const JointState>;

}  // namespace handpose::ros_node
