// The operator's picture of a run: what `handmatch run --show` puts in its
// window and `--record` writes to a video. Per camera, the frame with the hand
// mask's outline over it and, below, the estimated hand as that camera sees it
// (the model's silhouette and skeleton at the estimate, through the database's
// rig, flipped where the placement mirrors the camera); beside them the 21
// angles as bars in their anatomical ranges and the robot's state (the mapped
// target, what the safety guard sent, what the hand read back); a status line
// with the frame, the outcome and the rates.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "handpose/hand/hand_model.h"
#include "handpose/matcher/pipeline.h"
#include "handpose/render/silhouette_rasterizer.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

struct OperatorViewOptions {
  // The cameras' panels are the database's image size times this: a 320x240
  // database makes a 1,280 x 744 picture.
  double scale = 1.5;
  void Check() const;  // throws InputError
};

class OperatorView {
 public:
  // `rig`: the database's (its header), so that the estimate is drawn as the
  // database saw it; `mirror`: the placement's flips (PoseEstimator's options).
  OperatorView(const OperatorViewOptions& options, const HandModel& model, const CameraRig& rig,
               const std::array<bool, 2>& mirror);
  // The picture of one frame pair; `pairs_per_second`: the rate frames come
  // through the loop (wall time), shown beside the pipeline's own latency.
  // The reference is valid until the next call.
  const cv::Mat& Compose(const FrameResult& result, double pairs_per_second);
  cv::Size size() const { return picture_.size(); }

 private:
  void DrawCamera(const FrameResult& r, int cam, const cv::Rect& panel);
  void DrawEstimate(const FrameResult& r, int cam, const cv::Rect& panel);
  void DrawAngles(const FrameResult& r, const cv::Rect& area);
  void DrawRobot(const FrameResult& r, const cv::Rect& area);
  void DrawStatus(const FrameResult& r, double pairs_per_second, const cv::Rect& area);

  OperatorViewOptions o_;
  const HandModel& model_;
  CameraRig rig_;
  std::array<bool, 2> mirror_;
  cv::Size panel_;  // one camera's panel, view pixels
  std::array<cv::Rect, 2> frame_panels_, estimate_panels_;
  cv::Rect angles_, robot_, status_;
  cv::Mat picture_;
  SilhouetteRasterizer rasterizer_;
  PosedMesh posed_;
  cv::Mat silhouette_, scaled_;  // reused between frames
};

}  // namespace handpose
