// The BH8's joint names on ROS topics: those of models/robots/barrett_bh8.xml
// (MJCF) and barrett_bh8.urdf, so that a joint state drives either model.
#pragma once

#include <array>

#include "handpose/barrett/barrett_hand.h"

namespace handpose::ros_node {

// The commanded joints, one per motor (BarrettMotor order): the inner joint of
// each finger (the outer follows it, eq. 16) and the spread (F1 and F2 turn by it).
inline constexpr std::array<const char*, kBarrettMotors> kBarrettCommandNames{
    "f1_inner", "f2_inner", "f3_inner", "spread"};

// Every joint of the hand, for the read-back joint state.
inline constexpr std::array<const char*, 8> kBarrettJointNames{"f1_spread", "f1_inner", "f1_outer",
                                                               "f2_spread", "f2_inner", "f2_outer",
                                                               "f3_inner",  "f3_outer"};

}  // namespace handpose::ros_node
