#include "handpose/matcher/frame_source.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>

#include "handpose/core/error.h"

namespace handpose {

FrameSource::FrameSource(const std::string& spec) : spec_(spec) {
  if (spec.empty()) throw InputError("camera source", "empty");
  const bool index = std::all_of(spec.begin(), spec.end(), ::isdigit);
  if (index) {
    capture_.open(std::stoi(spec), cv::CAP_V4L2);
  } else if (spec.find('!') != std::string::npos) {
    capture_.open(spec, cv::CAP_GSTREAMER);
  } else if (spec.rfind("/dev/video", 0) == 0) {
    capture_.open(spec, cv::CAP_V4L2);
  } else if (spec.find('%') != std::string::npos) {
    char first[4096];
    std::snprintf(first, sizeof first, spec.c_str(), 0);
    char second[4096];
    std::snprintf(second, sizeof second, spec.c_str(), 1);
    if (!std::ifstream(first) && !std::ifstream(second)) {
      throw InputError(spec, "no image of the sequence exists (looked for " + std::string(first) +
                                 " and " + second + ")");
    }
    capture_.open(spec, cv::CAP_IMAGES);
  } else {
    if (!std::ifstream(spec)) throw InputError(spec, "no such video file");
    capture_.open(spec, cv::CAP_FFMPEG);
  }
  if (!capture_.isOpened()) {
    throw InputError(spec, "cannot open the stream (unsupported format, codec or device?)");
  }
  if (!capture_.read(first_) || first_.empty()) {
    throw InputError(spec, "the stream has no frames (unreadable or empty video?)");
  }
  have_first_ = true;
  size_ = first_.size();
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  if (fps > 0 && fps < 10000) fps_ = fps;
}

bool FrameSource::Read(cv::Mat* frame) {
  if (have_first_) {
    have_first_ = false;
    *frame = first_;
    first_ = cv::Mat();
  } else if (!capture_.read(*frame)) {
    return false;
  }
  if (!frame->empty() && frame->type() == CV_8UC1) cv::cvtColor(*frame, *frame, cv::COLOR_GRAY2BGR);
  ++frames_read_;
  return true;
}

}  // namespace handpose
