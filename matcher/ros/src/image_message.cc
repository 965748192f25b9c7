#include "image_message.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

namespace handpose::ros_node {

std::string ImageOfMessage(const Image& m, cv::Mat* bgr) {
  struct Encoding {
    const char* name;
    int channels;
    int to_bgr;  // cv::cvtColor code, -1: already BGR
  };
  static constexpr Encoding kEncodings[] = {{"bgr8", 3, -1},
                                            {"rgb8", 3, cv::COLOR_RGB2BGR},
                                            {"mono8", 1, cv::COLOR_GRAY2BGR},
                                            {"bgra8", 4, cv::COLOR_BGRA2BGR},
                                            {"rgba8", 4, cv::COLOR_RGBA2BGR}};
  const Encoding* e = nullptr;
  for (const Encoding& candidate : kEncodings) {
    if (m.encoding == candidate.name) e = &candidate;
  }
  if (e == nullptr) return fmt::format("image encoding '{}' is not supported", m.encoding);
  if (m.width == 0 || m.height == 0 || m.step < m.width * e->channels ||
      m.data.size() < static_cast<size_t>(m.step) * m.height) {
    return fmt::format("a {}x{} image of {} bytes does not add up", m.width, m.height,
                       m.data.size());
  }
  const cv::Mat view(m.height, m.width, CV_8UC(e->channels), const_cast<uint8_t*>(m.data.data()),
                     m.step);
  if (e->to_bgr < 0) {
    view.copyTo(*bgr);
  } else {
    cv::cvtColor(view, *bgr, e->to_bgr);
  }
  return "";
}

}  // namespace handpose::ros_node
