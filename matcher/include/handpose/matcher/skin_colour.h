// Is a mask's colour skin? A moving object or a lighting change in front of
// the background makes a mask as a hand does; skin has a narrow range of hue
// (red to yellow) and saturation, whatever its tone, while objects have any.
// The rule follows ../shared/papers/gil-rgbd-hand-sensing-barrett.txt section
// 3.2, equation (7) (hue and saturation), without the brightness thresholds of
// its equations (5)-(6), which are for light skin only.
#pragma once

#include <opencv2/core.hpp>

namespace handpose {

// Whether one BGR colour is skin-like.
bool IsSkinColour(const cv::Vec3b& bgr);

// The share of the mask's pixels (every 2nd of every 2nd row) with a skin-like
// colour in the frame; 0 for an empty mask. `content`, when not empty, is a
// box that holds every set pixel of the mask: the same share, sooner.
double SkinFraction(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& content = {});

}  // namespace handpose
