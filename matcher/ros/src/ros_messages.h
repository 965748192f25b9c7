// The ROS message types the nodes use, on RosAllocator (ros_allocator.h says why).
#pragma once

#include "ros_allocator.h"

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include "handpose_ros/MoveHand.h"  // generated from srv/MoveHand.srv

namespace handpose::ros_node {

using Image = sensor_msgs::Image_<RosAllocator<void>>;
using JointState = sensor_msgs::JointState_<RosAllocator<void>>;
using Float32 = std_msgs::Float32_<RosAllocator<void>>;
using String = std_msgs::String_<RosAllocator<void>>;
using TFMessage = tf2_msgs::TFMessage_<RosAllocator<void>>;
using ImagePtr = boost::shared_ptr<const Image>;
using JointStatePtr = boost::shared_ptr<const JointState>;
using MoveHand = handpose_ros::MoveHand;  // generated on RosAllocator

}  // namespace handpose::ros_node
