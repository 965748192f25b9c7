#include "handpose/matcher/pipeline.h"

#include <chrono>

#include "handpose/core/error.h"
#include "handpose/core/log.h"

namespace handpose {

Pipeline::Pipeline(StereoSource* source, PoseEstimator* estimator, const HandModel& model,
                   const PipelineOptions& options)
    : Pipeline(source->background(), estimator, model, options) {
  source_ = source;
}

Pipeline::Pipeline(const std::array<BackgroundModel, 2>& background, PoseEstimator* estimator,
                   const HandModel& model, const PipelineOptions& options)
    : estimator_(estimator), model_(model), options_(options) {
  estimator_->SetBackground(background);
}

void Pipeline::AddSink(FrameSink* sink) { sinks_.push_back(sink); }

void Pipeline::Process(const StereoFrame& input, FrameResult* r) {
  r->input = &input;
  if (!input.usable) {
    r->estimate.note = input.problem;
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  r->estimate = estimator_->FromFrames(input.images, input.time_s, options_.parallel);
  r->latency_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  r->masks = &estimator_->last_masks();
  if (arm_ != nullptr) {
    const auto t1 = std::chrono::steady_clock::now();
    r->arm = arm_->Estimate(*r->masks);
    r->arm_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t1).count();
    r->latency_us += r->arm_us;
  }
  Estimate& e = r->estimate;
  if (!e.hand) return;
  r->joints = model_.JointPositions(e.pose, options_.hand);
  for (const Eigen::Vector3d& j : r->joints) {
    if (j.allFinite()) continue;
    // Never to a sink: a non-finite joint is no estimate.
    e.hand = false;
    e.outcome = Outcome::kNotFinite;
    e.note = "the joint positions are not finite";
    return;
  }
}

FrameResult Pipeline::Step(const StereoFrame& input) {
  const PoseDatabase& db = estimator_->database();
  if (summary_.frames % options_.database_check_frames == 0 && !db.Unchanged()) {
    throw InputError(db.path(),
                     "the database file was rewritten while in use; replace a "
                     "database by renaming a new file over it, never in place");
  }
  FrameResult result;
  Process(input, &result);
  const StageTimes& t = result.estimate.times;
  summary_.stages.extraction_us += t.extraction_us;
  summary_.stages.features_us += t.features_us;
  summary_.stages.search_us += t.search_us;
  summary_.stages.refine_us += t.refine_us;
  summary_.stages.filter_us += t.filter_us;
  summary_.latency_us += result.latency_us;
  summary_.arm_us += result.arm_us;
  summary_.with_arm += result.arm && result.arm->found;
  summary_.with_hand += result.estimate.hand;
  ++summary_.frames;
  for (FrameSink* sink : sinks_) sink->Consume(&result);
  return result;
}

void Pipeline::RecaptureBackground() {
  if (source_->RecaptureBackground()) {
    estimator_->SetBackground(source_->background());
    LogInfo("background taken afresh from {} frame pairs", source_->background()[0].frames());
  } else {
    LogWarning("the background could not be taken afresh (the streams ended?): kept the old one");
  }
}

PipelineSummary Pipeline::Run(const std::atomic<int>* stop, std::atomic<int>* recapture) {
  HANDPOSE_CHECK(source_ != nullptr);  // Run needs the source constructor
  StereoFrame input;
  while (options_.max_frames < 0 || summary_.frames < options_.max_frames) {
    if (stop != nullptr && stop->load() != 0) {
      summary_.interrupted = true;
      break;
    }
    if (recapture != nullptr && recapture->exchange(0) != 0) RecaptureBackground();
    if (!source_->Next(&input)) break;
    Step(input);
  }
  return summary_;
}

}  // namespace handpose
