// Where the pipeline's frame pairs come from: the two cameras, their size, the
// background model taken from them, timestamps and pacing, behind one
// interface. CameraStereoSource reads two FrameSources (files, sequences,
// cameras, GStreamer); MemoryStereoSource serves frames held in memory (for
// benchmarks, where decoding is not the pipeline's work).
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handpose/matcher/frame_source.h"
#include "handpose/matcher/hand_extractor.h"

namespace handpose {

struct StereoFrame {
  long long index = 0;  // in the streams, background frames included
  double time_s = 0;    // camera 0's time
  // Live cameras: camera 1's grab after camera 0's (both are grabbed, then
  // both decoded, so that the two frames are near-simultaneous), ms.
  std::optional<double> grab_gap_ms;
  std::array<cv::Mat, 2> images;
  bool usable = false;  // both decoded, and of the source's size
  std::string problem;  // why not usable
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  // The next frame pair; false at the end of either stream.
  virtual bool Next(StereoFrame* frame) = 0;
  virtual const std::array<BackgroundModel, 2>& background() const = 0;
  virtual cv::Size size() const = 0;
  // Takes the background afresh from the next frames (the operator stepped
  // out of view, the light changed); false, keeping the old one, when the
  // source cannot or the streams ended first.
  virtual bool RecaptureBackground() { return false; }
};

struct CameraSourceOptions {
  FrameSourceOptions frames;
  // The background: the mean of the first `background_frames` of each stream,
  // or the images bg0 and bg1 (both or neither).
  int background_frames = 10;
  std::string bg0, bg1;
  bool realtime = false;  // pace recorded streams at their rate, as cameras deliver
  // The cameras' calibration (a rig file, docs/rig.md; "" for none): every
  // frame, background ones too, is undistorted with its lens model (the
  // intrinsics scaled when the frames are scaled), so that straight lines are
  // straight as in the database's renders.
  std::string cameras_rig;
  void Check() const;  // throws InputError
};

class CameraStereoSource : public StereoSource {
 public:
  // Opens both streams and takes the background. Throws InputError: a stream that
  // does not open, streams of different sizes, a background that does not fit or
  // that would use up a stream.
  CameraStereoSource(const std::string& cam0, const std::string& cam1,
                     const CameraSourceOptions& options);
  bool Next(StereoFrame* frame) override;
  const std::array<BackgroundModel, 2>& background() const override { return background_; }
  cv::Size size() const override { return streams_[0].size(); }
  // The mean of the next background_frames pairs (also when the background
  // came from images).
  bool RecaptureBackground() override;

  // Reads up to `count` pairs ahead (e.g. to find the placement); Next returns them first.
  const std::vector<StereoFrame>& Peek(int count);
  const FrameSource& stream(int cam) const { return streams_[cam]; }
  // One line per stream: its size, any scaling, where its rate comes from.
  std::string Describe(int cam) const;
  // Live cameras: how far apart the two grabs were and the frames each
  // dropped, for the end of a run; "" for recorded streams.
  std::string CaptureSummary() const;

 private:
  void TakeBackground();
  bool Read(StereoFrame* frame);                  // from the streams, unpaced
  void PrepareUndistortion();                     // the maps of options_.cameras_rig
  void Undistort(int cam, cv::Mat* image) const;  // in place; nothing without a rig

  CameraSourceOptions options_;
  std::array<FrameSource, 2> streams_;
  std::array<BackgroundModel, 2> background_;
  std::vector<StereoFrame> ahead_;
  size_t next_ahead_ = 0;
  bool ended_ = false;
  long long next_index_ = 0;
  long long live_pairs_ = 0;                // pairs grabbed from live cameras
  double gap_sum_ms_ = 0, gap_max_ms_ = 0;  // of |grab_gap_ms| over them
  bool started_ = false;
  double first_time_ = 0;
  int64_t start_ns_ = 0;
  std::array<cv::Mat, 2> undistort_x_, undistort_y_;  // cv::remap's maps (empty: none)
};

class MemoryStereoSource : public StereoSource {
 public:
  // Frame pairs at `fps`, over and over `repeat` times.
  MemoryStereoSource(std::vector<std::array<cv::Mat, 2>> frames,
                     std::array<BackgroundModel, 2> background, double fps, int repeat = 1);
  bool Next(StereoFrame* frame) override;
  const std::array<BackgroundModel, 2>& background() const override { return background_; }
  cv::Size size() const override { return frames_.empty() ? cv::Size() : frames_[0][0].size(); }
  size_t pairs() const { return frames_.size(); }

 private:
  std::vector<std::array<cv::Mat, 2>> frames_;
  std::array<BackgroundModel, 2> background_;
  double fps_;
  int repeat_;
  size_t served_ = 0;
};

}  // namespace handpose
