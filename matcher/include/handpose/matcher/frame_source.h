// A camera stream: a video file, an image sequence ("frames/%04d.png"), a V4L2
// device ("/dev/video0" or an index "0"), or a GStreamer pipeline (anything with
// a "!"). Every frame comes out as 8-bit BGR, whatever the source stores (grey,
// BGRA, 16 bits), scaled down to fit a working size, with its time.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>

namespace handpose {

namespace internal {
class ImageSequence;
}

struct FrameSourceOptions {
  // The frame rate of a source that has none of its own (an image sequence);
  // > 0 also overrides a video file's. Live cameras are timed by the clock.
  double fps = 0;
  static constexpr double kDefaultSequenceFps = 30;
  // Frames larger than this are scaled down to fit (aspect kept), so that the
  // work and memory per frame are bounded whatever the camera; 0 x 0: no limit.
  cv::Size max_size{0, 0};
  // V4L2 cameras only (a GStreamer pipeline sets its own caps): the capture
  // size and rate asked of the device (0: its own), and whether to switch
  // auto exposure and auto white balance off where the driver allows, keeping
  // the values they had reached (v4l2-ctl's exposure_auto=1,
  // white_balance_automatic=0), so that they do not fight the background
  // model. What the device would not do is logged.
  cv::Size camera_size{0, 0};
  double camera_fps = 0;
  bool lock_exposure = false;
  void Check() const;  // throws InputError
};

class FrameSource {
 public:
  // Opens the source and reads its first frame. Throws InputError naming the
  // source: a missing file, a bad image pattern, cannot open or decode, no frames.
  explicit FrameSource(const std::string& spec, const FrameSourceOptions& options = {});
  ~FrameSource();
  FrameSource(FrameSource&&) noexcept;

  // The next frame (CV_8UC3, size()) and its time in seconds from the stream's
  // start; false at the end of the stream (see end_reason()). A frame that
  // cannot be decoded comes out empty and the stream goes on.
  bool Read(cv::Mat* frame, double* time_s = nullptr);
  // Read in two steps, so that two cameras are grabbed close together and
  // decoded after: Grab takes the next frame from the device or file without
  // decoding it (false at the end), Retrieve decodes what was grabbed.
  bool Grab();
  void Retrieve(cv::Mat* frame, double* time_s = nullptr);
  // Live cameras: when the last frame was grabbed (steady clock, ns).
  int64_t grabbed_ns() const { return grabbed_ns_; }
  // V4L2 cameras: frames the device made that were never read (the gaps in
  // its buffers' timestamps longer than one and a half periods) since the
  // stream opened; nothing for other sources (OpenCV's GStreamer backend
  // reports the pipeline's position, not the buffer's time).
  std::optional<long long> dropped() const;
  cv::Size size() const { return size_; }
  cv::Size native_size() const { return native_size_; }  // before scaling
  double fps() const { return fps_; }
  // Where fps() comes from: "the video", "--fps", "the default for image sequences", "the clock".
  const std::string& fps_source() const { return fps_source_; }
  bool live() const { return live_; }  // a camera: timed by the clock, not paced
  const std::string& spec() const { return spec_; }
  int frames_read() const { return frames_read_; }
  // Why the stream ended, when there is more to say than "the end": a gap in an
  // image sequence, a camera that stopped delivering.
  const std::string& end_reason() const { return end_reason_; }

 private:
  void ApplyCameraControls();           // options_'s camera_size, camera_fps, lock_exposure
  bool ReadRaw(cv::Mat* image);         // GrabRaw then RetrieveRaw
  bool GrabRaw();                       // the next frame from the device, file or sequence
  void RetrieveRaw(cv::Mat* image);     // what GrabRaw took, decoded; empty when it cannot be
  void CountDrops();                    // from the device's timestamp of the frame just retrieved
  cv::Mat Prepare(const cv::Mat& raw);  // to BGR, scaled; empty when unusable

  std::string spec_;
  FrameSourceOptions options_;
  cv::VideoCapture capture_;
  std::unique_ptr<internal::ImageSequence> sequence_;
  cv::Mat first_;
  bool have_first_ = false;
  cv::Size size_, native_size_;
  double fps_ = FrameSourceOptions::kDefaultSequenceFps;
  std::string fps_source_;
  bool live_ = false;
  int64_t start_ns_ = 0;
  int frames_read_ = 0;
  cv::Mat grabbed_;  // an image sequence's frame between GrabRaw and RetrieveRaw
  int64_t grabbed_ns_ = 0;
  long long dropped_ = 0;
  bool v4l2_ = false;
  double last_device_ms_ = 0;  // the device's timestamp of the last frame (0: none)
  std::string end_reason_;
};

}  // namespace handpose
