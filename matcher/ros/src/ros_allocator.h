// An allocator that still has `rebind`, for ROS 1's message types: their
// generated headers name ContainerAllocator::rebind, which std::allocator lost
// in C++20 (the project's language), so the std::allocator instances
// (sensor_msgs::JointState and the like) do not compile here. The wire format
// does not depend on the allocator. The nodes' own service (srv/) is generated
// with this allocator as its default.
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
