// Masks with known geometry for the feature tests.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

namespace handpose::test {

// A hand-like silhouette: palm, four fingers, a thumb and a forearm that leaves the
// image, everything rotated by `angle_deg` (clockwise on screen) about the wrist.
inline cv::Mat SyntheticHand(double angle_deg, cv::Size size = {320, 240},
                             cv::Point2d wrist = {160, 165}) {
  const double a = angle_deg * CV_PI / 180.0;
  const auto place = [&](std::vector<cv::Point2d> pts) {
    std::vector<cv::Point> out;
    for (const auto& p : pts) {
      out.emplace_back(cvRound(wrist.x + p.x * std::cos(a) - p.y * std::sin(a)),
                       cvRound(wrist.y + p.x * std::sin(a) + p.y * std::cos(a)));
    }
    return out;
  };
  std::vector<std::vector<cv::Point>> polys;
  polys.push_back(place({{-20, 0}, {20, 0}, {27, 400}, {-27, 400}}));  // forearm
  polys.push_back(place({{-26, 2}, {26, 2}, {30, -62}, {-30, -62}}));  // palm
  const double centres[4] = {-22, -7.5, 7.5, 22};
  const double lengths[4] = {34, 50, 54, 46};
  for (int f = 0; f < 4; ++f) {
    const double c = centres[f], l = lengths[f];
    polys.push_back(place({{c - 5, -60}, {c + 5, -60}, {c + 5, -60 - l}, {c - 5, -60 - l}}));
  }
  polys.push_back(place({{24, -12}, {31, -22}, {58, -52}, {49, -60}, {20, -34}}));  // thumb
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  cv::fillPoly(mask, polys, cv::Scalar(255), cv::LINE_8);
  return mask;
}

}  // namespace handpose::test
