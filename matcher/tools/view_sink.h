// handmatch run's --show and --record: each frame pair's operator view
// (operator_view.h) in a window, with keys, and/or into a video.
#pragma once

#include <opencv2/videoio.hpp>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "handpose/matcher/operator_view.h"
#include "handpose/matcher/pipeline.h"

namespace handpose::cli {

struct ViewSinkOptions {
  bool show = false;                      // a window (needs a display: RequireDisplay)
  std::string record;                     // a video file (.avi: MJPEG, .mp4: MPEG-4), "" for none
  double record_fps = 30;                 // the video's rate: the streams'
  std::atomic<int>* stop = nullptr;       // q or Esc make it non-zero
  std::atomic<int>* recapture = nullptr;  // b makes it non-zero
};

// The window's keys: q or Esc stop (the run finishes as after Ctrl-C), p or
// space pause and go on, b takes the background afresh.
class ViewSink : public FrameSink {
 public:
  // Throws InputError when the video cannot be written (its folder, its type).
  ViewSink(const ViewSinkOptions& options, OperatorView* view);
  void Consume(FrameResult* result) override;

 private:
  void Show(const cv::Mat& picture);
  void HandleKey(int key);

  ViewSinkOptions o_;
  OperatorView* view_;
  cv::VideoWriter video_;
  std::optional<std::chrono::steady_clock::time_point> last_;
  double interval_s_ = 0;  // smoothed time between frame pairs
  bool paused_ = false;
};

// --record's file: a type it writes, in a folder that exists. Throws InputError.
void CheckVideoPath(const std::string& path);

// A window needs a display the GUI library can reach; without one OpenCV's Qt
// backend aborts. Throws EnvironmentError.
void RequireDisplay();

}  // namespace handpose::cli
