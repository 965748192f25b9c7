// The hand region of a binary mask: its largest 8-connected component, cropped.
#pragma once

#include <opencv2/core.hpp>

namespace handpose {

struct HandRegion {
  // The component alone (255) on 0, cropped to its bounding box plus a 1-pixel
  // border of 0, so that contours and distance transforms see the edge.
  cv::Mat mask;
  cv::Point offset;  // image coordinates of mask(0, 0)
  cv::Size image_size;
  cv::Rect box;  // the component's bounding box, image coordinates
  int area = 0;  // pixels in the component

  bool empty() const { return area == 0; }
  // True when the image pixel (image coordinates) lies on the image border.
  bool OnImageBorder(cv::Point p) const {
    return p.x <= 0 || p.y <= 0 || p.x >= image_size.width - 1 || p.y >= image_size.height - 1;
  }
};

// The image borders a box touches: kBorderLeft | kBorderTop | ... (0: none).
enum BorderSide : int { kBorderLeft = 1, kBorderTop = 2, kBorderRight = 4, kBorderBottom = 8 };
int BorderSides(const cv::Rect& box, cv::Size image_size);

// `mask` is CV_8UC1, any non-zero pixel is foreground. Components are 8-connected
// (a diagonal step joins, as finger tips touching at a corner do). Ties in area go
// to the component whose first pixel comes first in raster order. `content`,
// when not empty, is a box that holds every set pixel of the mask (a render
// knows what it drew): the same region, without scanning the rest.
HandRegion LargestComponent(const cv::Mat& mask, const cv::Rect& content = {});

}  // namespace handpose
