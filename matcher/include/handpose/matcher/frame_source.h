// A camera stream through OpenCV's VideoCapture: a video file, an image sequence
// ("frames/%04d.png"), a V4L2 device ("/dev/video0" or an index "0"), or a
// GStreamer pipeline (anything with a "!").
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace handpose {

class FrameSource {
 public:
  // Opens the source and reads its first frame. Throws InputError naming the
  // source: missing file, cannot open or decode, no frames.
  explicit FrameSource(const std::string& spec);
  // The next frame (BGR); false at the end of the stream or when the camera stops.
  bool Read(cv::Mat* frame);
  cv::Size size() const { return size_; }
  double fps() const { return fps_; }
  const std::string& spec() const { return spec_; }
  int frames_read() const { return frames_read_; }

 private:
  std::string spec_;
  cv::VideoCapture capture_;
  cv::Mat first_;
  bool have_first_ = false;
  cv::Size size_;
  double fps_ = 30;
  int frames_read_ = 0;
};

}  // namespace handpose
