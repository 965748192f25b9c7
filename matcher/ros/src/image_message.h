// sensor_msgs/Image to an OpenCV BGR frame (what the estimator takes), without
// cv_bridge: the encodings cameras publish (bgr8, rgb8, mono8, bgra8, rgba8).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "ros_messages.h"

namespace handpose::ros_node {

// Fills *bgr (a copy) and returns "", or returns why the message is unusable.
std::string ImageOfMessage(const Image& message, cv::Mat* bgr);

}  // namespace handpose::ros_node
