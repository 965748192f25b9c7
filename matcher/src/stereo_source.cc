#include "handpose/matcher/stereo_source.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <chrono>
#include <thread>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {
namespace {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void CameraSourceOptions::Check() const {
  frames.Check();
  if (bg0.empty() != bg1.empty()) throw InputError("--bg0/--bg1", "give both or neither");
  if (bg0.empty() && (background_frames < 1 || background_frames > 10000)) {
    throw InputError("--background", "must be 1 to 10000 frames");
  }
}

CameraStereoSource::CameraStereoSource(const std::string& cam0, const std::string& cam1,
                                       const CameraSourceOptions& options)
    : options_(options),
      streams_{FrameSource(cam0, options.frames), FrameSource(cam1, options.frames)} {
  options_.Check();
  const FrameSource &s0 = streams_[0], &s1 = streams_[1];
  if (s0.size() != s1.size()) {
    throw InputError(cam1, fmt::format("frames are {}x{}, camera 0's are {}x{}",
                                       s1.native_size().width, s1.native_size().height,
                                       s0.native_size().width, s0.native_size().height));
  }
  PrepareUndistortion();
  TakeBackground();
  next_index_ = s0.frames_read();
}

void CameraStereoSource::PrepareUndistortion() {
  if (options_.cameras_rig.empty()) return;
  const CameraRig rig = CameraRig::Load(options_.cameras_rig);
  for (int cam = 0; cam < 2; ++cam) {
    const PinholeCamera& c = rig.cameras[cam];
    const cv::Size native = streams_[cam].native_size(), used = size();
    if (native.width * c.height != native.height * c.width) {
      throw InputError(
          options_.cameras_rig,
          fmt::format("camera {} was calibrated at {}x{}, but {} is {}x{}: another "
                      "aspect ratio",
                      cam, c.width, c.height, streams_[cam].spec(), native.width, native.height));
    }
    // The calibration at the working size (frames may be scaled down).
    const PinholeCamera w = Scaled(c, static_cast<double>(used.width) / c.width);
    const cv::Matx33d k(w.fx, 0, w.cx, 0, w.fy, w.cy, 0, 0, 1);
    cv::initUndistortRectifyMap(k, c.distortion, cv::noArray(), k, used, CV_16SC2,
                                undistort_x_[cam], undistort_y_[cam]);
  }
}

void CameraStereoSource::Undistort(int cam, cv::Mat* image) const {
  if (undistort_x_[cam].empty() || image->empty() || image->size() != size()) return;
  cv::Mat straight;
  cv::remap(*image, straight, undistort_x_[cam], undistort_y_[cam], cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
  *image = straight;
}

void CameraStereoSource::TakeBackground() {
  if (!options_.bg0.empty()) {
    const std::string paths[2] = {options_.bg0, options_.bg1};
    for (int cam = 0; cam < 2; ++cam) {
      cv::Mat bg = ReadBgrImage(paths[cam]);
      FitWithin(size(), &bg);
      if (bg.size() != size()) {
        throw InputError(paths[cam], fmt::format("the background is {}x{}, the camera frames {}x{}",
                                                 bg.cols, bg.rows, size().width, size().height));
      }
      Undistort(cam, &bg);
      background_[cam].Add(bg);
    }
    return;
  }
  const int k = options_.background_frames;
  for (int cam = 0; cam < 2; ++cam) {
    FrameSource& s = streams_[cam];
    cv::Mat frame;
    for (int i = 0; i < k; ++i) {
      if (!s.Read(&frame)) {
        throw InputError(s.spec(), fmt::format("the stream has only {} frames: --background {} "
                                               "leaves none to estimate",
                                               s.frames_read(), k));
      }
      if (frame.empty() || frame.size() != s.size()) continue;
      Undistort(cam, &frame);
      background_[cam].Add(frame);
    }
    if (background_[cam].empty()) {
      throw InputError(s.spec(), "no readable frame for the background model");
    }
  }
}

bool CameraStereoSource::RecaptureBackground() {
  std::array<BackgroundModel, 2> fresh;
  StereoFrame f;
  for (int i = 0; i < options_.background_frames && Next(&f); ++i) {
    if (!f.usable) continue;
    for (int cam = 0; cam < 2; ++cam) fresh[cam].Add(f.images[cam]);
  }
  if (fresh[0].empty()) return false;
  background_ = std::move(fresh);
  return true;
}

std::string CameraStereoSource::CaptureSummary() const {
  if (live_pairs_ == 0) return "";
  const auto dropped = [this](int cam) {
    const std::optional<long long> n = streams_[cam].dropped();
    return n ? std::to_string(*n) : std::string("not known");
  };
  return fmt::format(
      "capture: {} pairs, the two grabs {:.2f} ms apart on average (at most {:.2f}); frames "
      "made but never read: {}, {} (counted from V4L2 buffer timestamps only)",
      live_pairs_, gap_sum_ms_ / live_pairs_, gap_max_ms_, dropped(0), dropped(1));
}

std::string CameraStereoSource::Describe(int cam) const {
  const FrameSource& s = streams_[cam];
  return fmt::format(
      "{}: {}x{}{}, {} at {:.4g} fps ({})", s.spec(), s.native_size().width, s.native_size().height,
      s.size() != s.native_size() ? fmt::format(" scaled to {}x{}", s.size().width, s.size().height)
                                  : "",
      s.live() ? "live" : "timed", s.fps(), s.fps_source());
}

bool CameraStereoSource::Read(StereoFrame* f) {
  if (ended_) return false;
  // Both grabbed before either is decoded: a live pair is near-simultaneous.
  const bool ok0 = streams_[0].Grab();
  const bool ok1 = streams_[1].Grab();
  if (!ok0 || !ok1) {
    ended_ = true;
    for (int cam = 0; cam < 2; ++cam) {
      const FrameSource& s = streams_[cam];
      if (!(cam == 0 ? ok0 : ok1) && !s.end_reason().empty()) {
        LogWarning("{}: {}", s.spec(), s.end_reason());
      }
    }
    if (ok0 != ok1) {
      const FrameSource& done = streams_[ok0 ? 1 : 0];
      LogWarning("{} ended after {} frames, {} goes on; stopping", done.spec(), done.frames_read(),
                 streams_[ok0 ? 0 : 1].spec());
    }
    return false;
  }
  double t1 = 0;
  streams_[0].Retrieve(&f->images[0], &f->time_s);
  streams_[1].Retrieve(&f->images[1], &t1);
  f->grab_gap_ms.reset();
  if (streams_[0].live() && streams_[1].live()) {
    const double gap = (streams_[1].grabbed_ns() - streams_[0].grabbed_ns()) * 1e-6;
    f->grab_gap_ms = gap;
    ++live_pairs_;
    gap_sum_ms_ += std::abs(gap);
    gap_max_ms_ = std::max(gap_max_ms_, std::abs(gap));
  }
  f->index = next_index_++;
  const bool decoded = !f->images[0].empty() && !f->images[1].empty();
  f->usable = decoded && f->images[0].size() == size() && f->images[1].size() == size();
  f->problem = f->usable ? "" : decoded ? "the frame size changed" : "a frame could not be decoded";
  if (f->usable) {
    for (int cam = 0; cam < 2; ++cam) Undistort(cam, &f->images[cam]);
  }
  return true;
}

const std::vector<StereoFrame>& CameraStereoSource::Peek(int count) {
  while (static_cast<int>(ahead_.size() - next_ahead_) < count) {
    StereoFrame f;
    if (!Read(&f)) break;
    ahead_.push_back(std::move(f));
  }
  return ahead_;
}

bool CameraStereoSource::Next(StereoFrame* frame) {
  if (next_ahead_ < ahead_.size()) {
    *frame = ahead_[next_ahead_++];
    if (next_ahead_ == ahead_.size()) ahead_.clear(), next_ahead_ = 0;
  } else if (!Read(frame)) {
    return false;
  }
  if (options_.realtime && !streams_[0].live()) {
    // Deliver each frame when a camera would have: at its time after the first.
    if (!started_) {
      started_ = true;
      first_time_ = frame->time_s;
      start_ns_ = NowNs();
    }
    const auto due = std::chrono::nanoseconds(
        start_ns_ + static_cast<int64_t>((frame->time_s - first_time_) * 1e9) - NowNs());
    if (due.count() > 0) std::this_thread::sleep_for(due);
  }
  return true;
}

MemoryStereoSource::MemoryStereoSource(std::vector<std::array<cv::Mat, 2>> frames,
                                       std::array<BackgroundModel, 2> background, double fps,
                                       int repeat)
    : frames_(std::move(frames)), background_(std::move(background)), fps_(fps), repeat_(repeat) {}

bool MemoryStereoSource::Next(StereoFrame* f) {
  if (frames_.empty() || served_ >= frames_.size() * repeat_) return false;
  const size_t i = served_ % frames_.size();
  f->index = static_cast<long long>(served_);
  f->time_s = served_ / fps_;
  f->images = frames_[i];
  f->usable = true;
  f->problem.clear();
  ++served_;
  return true;
}

}  // namespace handpose
