// From two views to joint angles: features of both masks (the shared
// FeatureExtractor), the two-stage search, a blend of the best entries, an
// optional re-ranking towards the previous pose, the temporal filter.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>

#include "handpose/features/feature_extractor.h"
#include "handpose/matcher/hand_extractor.h"
#include "handpose/matcher/pose_search.h"
#include "handpose/matcher/temporal_filter.h"

namespace handpose {

struct EstimatorOptions {
  ExtractorOptions extractor;
  SearchOptions search;
  FilterOptions filter;
  // A distance-weighted mean (weights 1 / (1 + distance)) of the k best entries;
  // false: the best entry alone (the paper).
  bool blend = true;
  // > 0: candidates are re-ranked by distance + prior_weight x the mean absolute
  // difference (degrees) of their finger angles from the previous estimate (the
  // paper's earlier system searched near its previous result).
  double prior_weight = 0;
  int prior_pool = 50;                       // candidates considered when re-ranking
  std::array<bool, 2> mirror{false, false};  // flip a camera's mask left-right first
  void Check() const;                        // throws InputError
};

struct StageTimes {
  double extraction_us = 0, features_us = 0, search_us = 0, filter_us = 0;
};

struct Estimate {
  bool hand = false;  // false: no hand in either view ("no hand" state)
  HandPose pose;      // filtered
  HandPose raw;       // before the filter
  int camera = -1;    // the stage-1 camera
  uint64_t candidates = 0;
  int widenings = 0;
  bool exhaustive = false;
  float distance = 0;    // of the best entry, cell units
  float confidence = 0;  // 1 - (rms cell difference / 0.5), clamped to [0, 1]
  std::array<FeatureStatus, 2> status{FeatureStatus::kNoHand, FeatureStatus::kNoHand};
  uint32_t best_entry = 0;
  StageTimes times;
};

class PoseEstimator {
 public:
  // `db` must outlive the estimator.
  PoseEstimator(const PoseDatabase& db, const EstimatorOptions& options);
  ~PoseEstimator();

  // From the two hand masks (CV_8UC1).
  Estimate FromMasks(const std::array<cv::Mat, 2>& masks, double time_s);
  // From the two camera frames (CV_8UC3): extraction, then as FromMasks. With
  // `parallel`, the cameras are extracted and featured on two threads.
  Estimate FromFrames(const std::array<cv::Mat, 2>& frames,
                      const std::array<BackgroundModel, 2>& background, double time_s,
                      bool parallel = false);
  // The hand masks of two frames (extraction only).
  void Masks(const std::array<cv::Mat, 2>& frames, const std::array<BackgroundModel, 2>& background,
             std::array<cv::Mat, 2>* masks);
  // The query views of two masks (features only), e.g. to test placements.
  QueryViews Views(const std::array<cv::Mat, 2>& masks, std::array<FeatureStatus, 2>* status);
  const PoseSearch& search() const { return *search_; }
  const PoseDatabase& database() const { return db_; }
  const EstimatorOptions& options() const { return options_; }
  void set_mirror(const std::array<bool, 2>& mirror) { options_.mirror = mirror; }
  void Reset();  // forget the previous pose (a new clip)

 private:
  Estimate Finish(const QueryViews& views, double time_s, Estimate e);
  StoredView ViewOf(const cv::Mat& mask, int cam, FeatureStatus* status);

  const PoseDatabase& db_;
  EstimatorOptions options_;
  FeatureExtractor features_;
  std::unique_ptr<PoseSearch> search_;
  std::array<HandExtractor, 2> extractors_;
  PoseFilter filter_;
  bool have_previous_ = false;
  HandPose previous_;
  std::array<cv::Mat, 2> masks_, flipped_;
  SearchResult result_;
};

}  // namespace handpose
