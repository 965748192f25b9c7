// From two views to joint angles: features of both masks (the shared
// FeatureExtractor), the search, an optional re-ranking towards the previous
// pose, the result from the best entries (a local regression on their cells,
// or a blend), the optional refinement (a fit of the model to both views),
// the temporal filter.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "handpose/features/feature_extractor.h"
#include "handpose/matcher/hand_extractor.h"
#include "handpose/matcher/local_regression.h"
#include "handpose/matcher/pose_refiner.h"
#include "handpose/matcher/pose_search.h"
#include "handpose/matcher/temporal_filter.h"
#include "handpose/matcher/view_plausibility.h"

namespace handpose {

struct EstimatorOptions {
  ExtractorOptions extractor;
  PlausibilityOptions plausibility;
  SearchOptions search;
  FilterOptions filter;
  RefineOptions refine;
  // Views that must show a plausible hand; with 2 a frame where one camera
  // sees nothing usable is "no hand" (one view cannot tell depth).
  int min_views = 2;
  // Below this the estimate is "no hand": calibrated with bench_confidence so
  // that garbage frames fall below it and frames of a hand above (docs/matcher.md).
  double min_confidence = 0.2;
  // The result from the nearest entries: a local regression of their angles on
  // their cells (regression.neighbors > 0), else a distance-weighted mean
  // (weights 1 / (1 + distance)) of the k best; false: the best entry alone
  // (the paper).
  bool blend = true;
  RegressionOptions regression;
  // > 0: candidates are re-ranked by distance + prior_weight x the mean absolute
  // difference (degrees) of their finger angles from the previous estimate (the
  // paper's earlier system searched near its previous result).
  double prior_weight = 0;
  int prior_pool = 50;                       // candidates considered when re-ranking
  std::array<bool, 2> mirror{false, false};  // flip a camera's mask left-right first
  void Check() const;                        // throws InputError
};

struct StageTimes {
  double extraction_us = 0, features_us = 0, search_us = 0, refine_us = 0, filter_us = 0;
};

// What became of a frame pair.
enum class Outcome : uint8_t {
  kHand,           // an estimate
  kRefusedViews,   // a view failed a plausibility gate, or too few views show a hand
  kNoMatch,        // no database entry has the views
  kLowConfidence,  // the best entry explains the views too badly
  kNotFinite,      // the estimate held a non-finite value
};

struct Estimate {
  Outcome outcome = Outcome::kRefusedViews;
  bool hand = false;  // false: "no hand" (nothing, garbage, or too unsure); `note` says why
  HandPose pose;      // filtered
  HandPose raw;       // before the filter
  int camera = -1;    // the stage-1 camera
  uint64_t candidates = 0;
  int widenings = 0;
  bool exhaustive = false;
  float distance = 0;    // of the best entry, cell units
  float confidence = 0;  // in [0, 1]: how well the best entry explains both views
  float area_ratio = 0;  // query hand area / the best entry's (geometric mean over views)
  std::array<FeatureStatus, 2> status{FeatureStatus::kNoHand, FeatureStatus::kNoHand};
  std::array<ViewCheck, 2> checks{ViewCheck::kNoHand, ViewCheck::kNoHand};
  std::array<float, 2> brightness_ratio{1, 1};  // ViewEvidence, per camera
  std::array<float, 2> skin_fraction{1, 1};     // ViewEvidence, per camera
  std::string note;  // when !hand: why, e.g. "camera 0: the mask covers too much ..."
  uint32_t best_entry = 0;
  // With --refine, when both views have a hand: the fit's objective at the
  // lookup's pose and at the refined one (raw), and the renders it took.
  double fit_before = 0, fit_after = 0;
  int fit_evaluations = 0;
  StageTimes times;
};

class PoseEstimator {
 public:
  // `db` must outlive the estimator. Throws InputError when the options are bad,
  // the database was built with other feature parameters than this program's,
  // or (with refine) the mesh is not the database's.
  PoseEstimator(const PoseDatabase& db, const EstimatorOptions& options);
  ~PoseEstimator();

  // The hand-free view of each camera that extraction subtracts (FromFrames,
  // Masks); starts the extraction afresh (the extractors learn from the frames).
  void SetBackground(const std::array<BackgroundModel, 2>& background);

  // From the two hand masks (CV_8UC1).
  Estimate FromMasks(const std::array<cv::Mat, 2>& masks, double time_s);
  // From the two camera frames (CV_8UC3): extraction against the background,
  // then as FromMasks. With `parallel`, the cameras are extracted and featured
  // on two threads, and the fit renders two trials at once.
  Estimate FromFrames(const std::array<cv::Mat, 2>& frames, double time_s, bool parallel = false);
  // The hand masks of two frames (extraction only).
  void Masks(const std::array<cv::Mat, 2>& frames, std::array<cv::Mat, 2>* masks);
  // The masks the last FromFrames extracted (to write or show them).
  const std::array<cv::Mat, 2>& last_masks() const { return masks_; }
  // The query views of two masks (features and the plausibility gates), e.g. to
  // test placements; a view that fails a gate is marked as without a hand.
  QueryViews Views(const std::array<cv::Mat, 2>& masks, std::array<FeatureStatus, 2>* status,
                   std::array<ViewCheck, 2>* checks = nullptr);
  const PoseSearch& search() const { return *search_; }
  const PoseDatabase& database() const { return db_; }
  const EstimatorOptions& options() const { return options_; }
  void Reset();  // forget the previous pose (a new clip)

 private:
  Estimate Finish(const QueryViews& views, double time_s, bool parallel, Estimate e);
  // The refinement of e->raw, when on and both views have a hand; `best`,
  // the lookup's candidates, set the pull's units (PullOf).
  void Refine(bool parallel, const std::vector<Neighbor>& best, Estimate* e);
  // Per DOF, the spread of the angle over the nearest candidates
  // (RefineOptions::prior_neighbours), within the pull's bounds.
  PullUnits PullOf(const std::vector<Neighbor>& best) const;
  HandExtractor& ExtractorOf(int cam);  // InputError before SetBackground
  // The query view of camera `cam`'s mask; `content`: a box holding every set
  // pixel of the mask (ExtractionStats::content), or empty.
  StoredView ViewOf(const cv::Mat& mask, int cam, const ViewEvidence& evidence,
                    FeatureStatus* status, ViewCheck* check, cv::Rect content = {});
  // Why the views do not make an estimate, or "" when they do.
  std::string RefuseViews(const Estimate& e) const;
  float Confidence(const QueryViews& views, const Neighbor& best, float* area_ratio) const;
  // Candidates re-ranked by distance + prior_weight x their finger-angle difference.
  void RerankTowardsPrevious(std::vector<Neighbor>* best) const;
  // The distance-weighted mean of the best entries (or the best alone).
  HandPose Blend(const std::vector<Neighbor>& best) const;
  bool Regresses() const { return options_.blend && options_.regression.neighbors > 0; }
  // From the candidates (best first): LocalRegression when both views have a
  // hand (it fits on both cameras' cells), else the blend or the best alone.
  HandPose Result(const QueryViews& views, std::vector<Neighbor>* best);

  const PoseDatabase& db_;
  EstimatorOptions options_;
  FeatureExtractor features_;
  std::unique_ptr<PoseSearch> search_;
  LocalRegression regression_;
  std::array<std::unique_ptr<HandExtractor>, 2> extractors_;  // made by SetBackground
  PoseFilter filter_;
  bool have_previous_ = false;
  HandPose previous_;
  std::array<cv::Mat, 2> masks_, flipped_;
  std::unique_ptr<HandModel> model_;      // with refine: the database's hand
  std::unique_ptr<PoseRefiner> refiner_;  // with refine
  std::array<cv::Mat, 2> upright_;        // with refine: ViewOf's upright hands
  std::array<FineView, 2> observed_;      // with refine: their fine cells (empty: none)
  SearchResult result_;
};

}  // namespace handpose
