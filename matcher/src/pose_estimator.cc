#include "handpose/matcher/pose_estimator.h"

#include <tbb/parallel_invoke.h>
#include <opencv2/core.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

double MicrosSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void EstimatorOptions::Check() const {
  extractor.Check();
  search.Check();
  filter.Check();
  if (!(prior_weight >= 0)) throw InputError("prior weight", "must not be negative");
  if (prior_pool < 1) throw InputError("prior pool", "must be positive");
}

PoseEstimator::PoseEstimator(const PoseDatabase& db, const EstimatorOptions& options)
    : db_(db),
      options_(options),
      extractors_{HandExtractor(options.extractor), HandExtractor(options.extractor)},
      filter_(options.filter) {
  options_.Check();
  SearchOptions search = options_.search;
  if (options_.prior_weight > 0) search.k = std::max(search.k, options_.prior_pool);
  search_ = std::make_unique<TwoStageSearch>(db, search);
}

PoseEstimator::~PoseEstimator() = default;

void PoseEstimator::Reset() {
  filter_.Reset();
  have_previous_ = false;
}

StoredView PoseEstimator::ViewOf(const cv::Mat& mask, int cam, FeatureStatus* status) {
  const cv::Mat* m = &mask;
  if (options_.mirror[cam]) {
    cv::flip(mask, flipped_[cam], 1);
    m = &flipped_[cam];
  }
  const HandFeatures f = features_.Extract(*m);
  *status = f.status;
  return StoredView::From(f);
}

QueryViews PoseEstimator::Views(const std::array<cv::Mat, 2>& masks,
                                std::array<FeatureStatus, 2>* status) {
  return {ViewOf(masks[0], 0, &(*status)[0]), ViewOf(masks[1], 1, &(*status)[1])};
}

void PoseEstimator::Masks(const std::array<cv::Mat, 2>& frames,
                          const std::array<BackgroundModel, 2>& background,
                          std::array<cv::Mat, 2>* masks) {
  for (int cam = 0; cam < 2; ++cam)
    extractors_[cam].Extract(frames[cam], background[cam], &(*masks)[cam]);
}

Estimate PoseEstimator::FromMasks(const std::array<cv::Mat, 2>& masks, double time_s) {
  Estimate e;
  const auto t0 = std::chrono::steady_clock::now();
  const QueryViews views = Views(masks, &e.status);
  e.times.features_us = MicrosSince(t0);
  return Finish(views, time_s, e);
}

Estimate PoseEstimator::FromFrames(const std::array<cv::Mat, 2>& frames,
                                   const std::array<BackgroundModel, 2>& background, double time_s,
                                   bool parallel) {
  Estimate e;
  QueryViews views;
  std::array<double, 2> extract_us{}, feature_us{};
  const auto one = [&](int cam) {
    const auto t0 = std::chrono::steady_clock::now();
    extractors_[cam].Extract(frames[cam], background[cam], &masks_[cam]);
    extract_us[cam] = MicrosSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    views[cam] = ViewOf(masks_[cam], cam, &e.status[cam]);
    feature_us[cam] = MicrosSince(t1);
  };
  if (parallel) {
    tbb::parallel_invoke([&] { one(0); }, [&] { one(1); });
  } else {
    one(0);
    one(1);
  }
  e.times.extraction_us = extract_us[0] + extract_us[1];
  e.times.features_us = feature_us[0] + feature_us[1];
  return Finish(views, time_s, e);
}

Estimate PoseEstimator::Finish(const QueryViews& views, double time_s, Estimate e) {
  const auto t0 = std::chrono::steady_clock::now();
  search_->Search(views, &result_);
  e.times.search_us = MicrosSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  e.hand = result_.hand && !result_.neighbors.empty();
  if (!e.hand) {
    e.times.filter_us = MicrosSince(t1);
    return e;
  }
  e.camera = result_.stage1_camera;
  e.candidates = result_.candidates;
  e.widenings = result_.widenings;
  e.exhaustive = result_.exhaustive;
  std::vector<Neighbor> best = result_.neighbors;
  if (options_.prior_weight > 0 && have_previous_) {
    // Re-rank towards the previous estimate, then keep k.
    std::vector<std::pair<double, size_t>> score;
    for (size_t i = 0; i < best.size(); ++i) {
      double diff = 0;
      const float* a = db_.angles() + static_cast<size_t>(best[i].entry) * kNumDofs;
      for (int d = 0; d < kNumFingerDofs; ++d) diff += std::abs(a[d] - previous_.deg[d]);
      score.push_back({best[i].distance + options_.prior_weight * diff / kNumFingerDofs, i});
    }
    std::sort(score.begin(), score.end());
    std::vector<Neighbor> reranked;
    for (const auto& [s, i] : score) reranked.push_back(best[i]);
    best = std::move(reranked);
  }
  best.resize(std::min<size_t>(best.size(), options_.search.k));
  e.best_entry = best.front().entry;
  e.distance = best.front().distance;
  const int compared_cells = kNumCells * ((views[0].status == 0 && views[1].status == 0 &&
                                           options_.search.cells == Stage2Cells::kBothCameras)
                                              ? 2
                                              : 1);
  const double rms = e.distance / std::sqrt(static_cast<double>(compared_cells)) / 255.0;
  // rms 0: the view is in the database; 0.5 (or more): as far as unrelated shapes.
  e.confidence = static_cast<float>(std::clamp(1.0 - rms / 0.5, 0.0, 1.0));
  const size_t used = options_.blend ? best.size() : 1;
  double total = 0;
  for (size_t i = 0; i < used; ++i) {
    const double w = 1.0 / (1.0 + best[i].distance);
    const float* a = db_.angles() + static_cast<size_t>(best[i].entry) * kNumDofs;
    for (int d = 0; d < kNumDofs; ++d) e.raw.deg[d] += w * a[d];
    total += w;
  }
  for (double& a : e.raw.deg) a /= total;
  e.pose = filter_.Filter(e.raw, time_s);
  previous_ = e.pose;
  have_previous_ = true;
  e.times.filter_us = MicrosSince(t1);
  return e;
}

}  // namespace handpose
