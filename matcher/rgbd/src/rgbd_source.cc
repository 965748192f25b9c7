#include "handpose/rgbd/rgbd_source.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <chrono>

#include "handpose/core/error.h"

#ifdef HANDPOSE_WITH_FREENECT
#include <libfreenect_sync.h>
#endif

namespace handpose {
namespace {

class FolderSource : public RgbdSource {
 public:
  explicit FolderSource(const std::string& dir) : sequence_(RgbdSequence::Open(dir)) {}
  bool Next(RgbdFrame* frame) override {
    if (next_ >= sequence_.size()) return false;
    try {
      *frame = sequence_.Read(next_);
    } catch (const InputError& e) {
      // One bad frame of a recording is that frame lost, as a camera's would be.
      *frame = {};
      frame->index = static_cast<long long>(next_);
      frame->error = e.what();
    }
    ++next_;
    return true;
  }
  const RgbdIntrinsics& intrinsics() const override { return sequence_.intrinsics(); }

 private:
  RgbdSequence sequence_;
  size_t next_ = 0;
};

#ifdef HANDPOSE_WITH_FREENECT
// libfreenect's synchronous wrapper: the newest colour frame and the depth
// registered to it (FREENECT_DEPTH_REGISTERED: millimetres on the colour pixels).
class KinectSource : public RgbdSource {
 public:
  explicit KinectSource(int index) : index_(index) {
    // The Kinect v1 colour camera's nominal intrinsics (what OpenNI assumes).
    intrinsics_.fx = intrinsics_.fy = 525;
    intrinsics_.cx = 319.5;
    intrinsics_.cy = 239.5;
    RgbdFrame probe;
    if (!Grab(&probe))
      throw EnvironmentError(fmt::format("kinect:{}", index),
                             "no Kinect found (libfreenect could not open the device: is it "
                             "plugged in, and may this user open it?)");
    first_ = std::move(probe);
    start_ = std::chrono::steady_clock::now();
  }
  ~KinectSource() override { freenect_sync_stop(); }
  bool Next(RgbdFrame* frame) override {
    if (first_.bgr.empty()) {
      if (!Grab(frame))
        throw EnvironmentError(fmt::format("kinect:{}", index_),
                               "the device stopped sending frames");
    } else {
      *frame = std::move(first_);
      first_ = {};
    }
    frame->index = count_++;
    frame->time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return true;
  }
  const RgbdIntrinsics& intrinsics() const override { return intrinsics_; }

 private:
  bool Grab(RgbdFrame* frame) {
    void* video = nullptr;
    void* depth = nullptr;
    uint32_t stamp = 0;
    if (freenect_sync_get_video(&video, &stamp, index_, FREENECT_VIDEO_RGB) != 0) return false;
    if (freenect_sync_get_depth(&depth, &stamp, index_, FREENECT_DEPTH_REGISTERED) != 0)
      return false;
    cv::Mat rgb(480, 640, CV_8UC3, video);
    cv::cvtColor(rgb, frame->bgr, cv::COLOR_RGB2BGR);
    cv::Mat(480, 640, CV_16UC1, depth).copyTo(frame->depth);
    return true;
  }
  int index_;
  RgbdIntrinsics intrinsics_;
  RgbdFrame first_;
  long long count_ = 0;
  std::chrono::steady_clock::time_point start_;
};
#endif

}  // namespace

std::unique_ptr<RgbdSource> OpenRgbdSource(const std::string& spec) {
  if (spec == "kinect" || spec.rfind("kinect:", 0) == 0) {
    int index = 0;
    if (spec.size() > 7) {
      try {
        index = std::stoi(spec.substr(7));
      } catch (const std::exception&) {
        throw InputError("--input", fmt::format("'{}': kinect:N needs a device number", spec));
      }
    }
#ifdef HANDPOSE_WITH_FREENECT
    return std::make_unique<KinectSource>(index);
#else
    throw EnvironmentError(spec,
                           "this build has no libfreenect (install libfreenect-dev and rebuild)");
#endif
  }
  return std::make_unique<FolderSource>(spec);
}

}  // namespace handpose
