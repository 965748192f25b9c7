// The one frame loop: a stereo source -> the estimator -> a frame result ->
// the sinks registered on it (the results writer, the robot, a masks folder, a
// viewer). `handmatch run`, `handmatch eval` and bench_pipeline run this loop;
// the Python module and the ROS node, whose frames arrive from elsewhere, push
// each pair through the same step.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <optional>
#include <vector>

#include "handpose/hand/hand_model.h"
#include "handpose/matcher/arm_pose.h"
#include "handpose/matcher/pose_estimator.h"
#include "handpose/matcher/stereo_source.h"
#include "handpose/robot/robot_output.h"

namespace handpose {

// What the pipeline made of one frame pair, handed to every sink in turn.
struct FrameResult {
  const StereoFrame* input = nullptr;
  Estimate estimate;                                     // estimate.hand false: see estimate.note
  std::array<Eigen::Vector3d, kNumMeshJoints> joints{};  // when estimate.hand: metres, hand frame
  double latency_us = 0;                          // extraction to the filtered pose, wall time
  const std::array<cv::Mat, 2>* masks = nullptr;  // the hand masks, when input->usable
  std::optional<RobotFrame> robot;                // what was sent, once a robot sink has run
  // The arm pose (rig frame), when the pipeline has an arm estimator and the
  // frames were usable.
  std::optional<ArmEstimate> arm;
  double arm_us = 0;  // the arm pose's share of the frame's time, wall time
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Every frame pair, in the order the sinks were added (a robot sink before
  // the writer, so that the writer records what was sent). May throw: the run
  // then ends with that error.
  virtual void Consume(FrameResult* result) = 0;
};

struct PipelineOptions {
  long long max_frames = -1;  // stop after this many pairs (-1: the whole stream)
  bool parallel = false;      // two threads: the cameras' extraction and features, the fit's trials
  Handedness hand = Handedness::kRight;
  // How often the database file is checked for having been rewritten under the run.
  long long database_check_frames = 30;
};

struct PipelineSummary {
  long long frames = 0, with_hand = 0;
  double latency_us = 0;  // summed over the frames
  StageTimes stages;      // summed over the frames
  double arm_us = 0;      // summed over the frames
  long long with_arm = 0;
  bool interrupted = false;
  double pairs_per_second() const { return latency_us > 0 ? 1e6 * frames / latency_us : 0; }
};

class Pipeline {
 public:
  // The source, estimator and model must outlive the pipeline; the estimator
  // takes the source's background.
  Pipeline(StereoSource* source, PoseEstimator* estimator, const HandModel& model,
           const PipelineOptions& options);
  // For frames pushed with Step (no source): the estimator takes `background`.
  Pipeline(const std::array<BackgroundModel, 2>& background, PoseEstimator* estimator,
           const HandModel& model, const PipelineOptions& options);
  void AddSink(FrameSink* sink);
  // The arm pose of every usable pair from the hand masks (it must outlive the
  // pipeline); none by default.
  void SetArmEstimator(const ArmEstimator* arm) { arm_ = arm; }
  // Runs until the source ends, max_frames, or *stop becomes non-zero (checked
  // between pairs: the pair in hand is finished and reaches every sink).
  // Whenever *recapture is non-zero (a key, a signal) it is reset and the
  // background taken afresh from the source's next frames.
  PipelineSummary Run(const std::atomic<int>* stop = nullptr,
                      std::atomic<int>* recapture = nullptr);
  // One pair through the estimator and every sink; `input` must outlive the
  // result (it points at it). Throws InputError when the database file was
  // rewritten under the run, and whatever a sink throws.
  FrameResult Step(const StereoFrame& input);
  const PipelineSummary& summary() const { return summary_; }

 private:
  void Process(const StereoFrame& input, FrameResult* result);
  void RecaptureBackground();  // from the source, into the estimator

  StereoSource* source_ = nullptr;
  PoseEstimator* estimator_;
  const HandModel& model_;
  PipelineOptions options_;
  std::vector<FrameSink*> sinks_;
  const ArmEstimator* arm_ = nullptr;
  PipelineSummary summary_;
};

}  // namespace handpose
