#include "handpose/matcher/pose_estimator.h"

#include <tbb/parallel_invoke.h>
#include <opencv2/core.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/matcher/skin_colour.h"

namespace handpose {
namespace {

double MicrosSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

bool BothViewsHaveAHand(const QueryViews& views) {
  return views[0].status == 0 && views[1].status == 0;
}

}  // namespace

void EstimatorOptions::Check() const {
  extractor.Check();
  plausibility.Check();
  if (min_views < 1 || min_views > 2) throw InputError("--min-views", "must be 1 or 2");
  if (!(min_confidence >= 0 && min_confidence < 1)) {
    throw InputError("--min-confidence", "must be in [0, 1)");
  }
  search.Check();
  filter.Check();
  if (refine.enabled) refine.Check();
  regression.Check();
  if (!(prior_weight >= 0)) throw InputError("prior weight", "must not be negative");
  if (prior_pool < 1) throw InputError("prior pool", "must be positive");
}

PoseEstimator::PoseEstimator(const PoseDatabase& db, const EstimatorOptions& options)
    : db_(db), options_(options), regression_(options.regression), filter_(options.filter) {
  options_.Check();
  if (db.header().feature_params != features_.options().ToJson()) {
    throw InputError(db.path(),
                     "built with other feature parameters than this program's; rebuild it");
  }
  SearchOptions search = options_.search;
  if (options_.prior_weight > 0) search.k = std::max(search.k, options_.prior_pool);
  if (Regresses()) search.k = std::max(search.k, options_.regression.neighbors);
  search_ = MakeSearch(db, search);
  if (options_.refine.enabled) {
    const DatabaseHeader& h = db.header();
    const std::string mesh =
        options_.refine.mesh_path.empty() ? DefaultMeshPath() : options_.refine.mesh_path;
    model_ = std::make_unique<HandModel>(LoadDatabaseHand(h, mesh, db.path()));
    refiner_ = std::make_unique<PoseRefiner>(
        options_.refine, *model_, CameraRig::Parse(h.rig, db.path() + " (rig attribute)"),
        DatabaseHandedness(h), features_.options());
  }
}

PoseEstimator::~PoseEstimator() = default;

void PoseEstimator::Reset() {
  filter_.Reset();
  have_previous_ = false;
}

StoredView PoseEstimator::ViewOf(const cv::Mat& mask, int cam, const ViewEvidence& evidence,
                                 FeatureStatus* status, ViewCheck* check, cv::Rect content) {
  const cv::Mat* m = &mask;
  if (options_.mirror[cam]) {
    cv::flip(mask, flipped_[cam], 1);
    m = &flipped_[cam];
    if (!content.empty()) content.x = mask.cols - content.br().x;
  }
  cv::Rect cutout;
  const HandFeatures f = features_.Extract(*m, &upright_[cam], &cutout, content);
  *status = f.status;
  *check = CheckView(f, evidence, options_.plausibility);
  observed_[cam].clear();
  if (refiner_ != nullptr && *check == ViewCheck::kPlausible) {
    observed_[cam] = refiner_->Observe(upright_[cam], cutout);
  }
  StoredView view = StoredView::From(f);
  // A view that is no hand must not be searched with.
  if (*check != ViewCheck::kPlausible) view = StoredView::From(HandFeatures{});
  return view;
}

QueryViews PoseEstimator::Views(const std::array<cv::Mat, 2>& masks,
                                std::array<FeatureStatus, 2>* status,
                                std::array<ViewCheck, 2>* checks) {
  std::array<ViewCheck, 2> local;
  std::array<ViewCheck, 2>& c = checks != nullptr ? *checks : local;
  return {ViewOf(masks[0], 0, {}, &(*status)[0], &c[0]),
          ViewOf(masks[1], 1, {}, &(*status)[1], &c[1])};
}

void PoseEstimator::SetBackground(const std::array<BackgroundModel, 2>& background) {
  for (int cam = 0; cam < 2; ++cam) {
    extractors_[cam] = HandExtractor::Create(options_.extractor, background[cam]);
  }
}

HandExtractor& PoseEstimator::ExtractorOf(int cam) {
  if (extractors_[cam] == nullptr) {
    throw InputError("frames", "no background was given before the first frame");
  }
  return *extractors_[cam];
}

void PoseEstimator::Masks(const std::array<cv::Mat, 2>& frames, std::array<cv::Mat, 2>* masks) {
  for (int cam = 0; cam < 2; ++cam) ExtractorOf(cam).Extract(frames[cam], &(*masks)[cam]);
}

Estimate PoseEstimator::FromMasks(const std::array<cv::Mat, 2>& masks, double time_s) {
  Estimate e;
  const auto t0 = std::chrono::steady_clock::now();
  const QueryViews views = Views(masks, &e.status, &e.checks);
  e.times.features_us = MicrosSince(t0);
  return Finish(views, time_s, false, e);
}

Estimate PoseEstimator::FromFrames(const std::array<cv::Mat, 2>& frames, double time_s,
                                   bool parallel) {
  Estimate e;
  QueryViews views;
  std::array<double, 2> extract_us{}, feature_us{};
  const auto one = [&](int cam) {
    const auto t0 = std::chrono::steady_clock::now();
    const ExtractionStats stats = ExtractorOf(cam).Extract(frames[cam], &masks_[cam]);
    extract_us[cam] = MicrosSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const ViewEvidence evidence{stats.brightness_ratio,
                                SkinFraction(frames[cam], masks_[cam], stats.content)};
    e.brightness_ratio[cam] = static_cast<float>(evidence.brightness_ratio);
    e.skin_fraction[cam] = static_cast<float>(evidence.skin_fraction);
    views[cam] = ViewOf(masks_[cam], cam, evidence, &e.status[cam], &e.checks[cam], stats.content);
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
  return Finish(views, time_s, parallel, e);
}

std::string PoseEstimator::RefuseViews(const Estimate& e) const {
  int plausible = 0;
  for (int cam = 0; cam < 2; ++cam) {
    const ViewCheck c = e.checks[cam];
    // Garbage in either view is a failed camera: never estimate from it.
    if (c != ViewCheck::kPlausible && c != ViewCheck::kNoHand && c != ViewCheck::kTooSmall) {
      return fmt::format("camera {}: {}", cam, ViewCheckDescription(c));
    }
    plausible += c == ViewCheck::kPlausible;
  }
  if (plausible >= options_.min_views) return "";
  for (int cam = 0; cam < 2; ++cam) {
    if (e.checks[cam] != ViewCheck::kPlausible) {
      return fmt::format("camera {}: {}", cam, ViewCheckDescription(e.checks[cam]));
    }
  }
  return "no hand";
}

float PoseEstimator::Confidence(const QueryViews& views, const Neighbor& best,
                                float* area_ratio) const {
  const int compared_cells =
      kNumCells *
      (BothViewsHaveAHand(views) && options_.search.cells == Stage2Cells::kBothCameras ? 2 : 1);
  const double rms = best.distance / std::sqrt(static_cast<double>(compared_cells)) / 255.0;
  double log_ratio = 0;
  int used = 0;
  for (int cam = 0; cam < 2; ++cam) {
    const uint32_t stored = db_.hand_area(cam)[best.entry];
    if (views[cam].status != 0 || stored == 0) continue;
    log_ratio += std::log(static_cast<double>(views[cam].hand_area) / stored);
    ++used;
  }
  log_ratio = used > 0 ? log_ratio / used : 0.0;
  *area_ratio = static_cast<float>(std::exp(log_ratio));
  // The shape: rms 0, the views are in the database; 0.5 (or more), as far as
  // unrelated shapes.
  const double shape = std::clamp(1.0 - rms / 0.5, 0.0, 1.0);
  // The size: a hand is within a factor of 2 in area of the entry that matches
  // it (hand sizes, a camera 30% nearer or farther); a head or a box that
  // matches in shape is often 3-10 times larger. Full up to 2x, nothing at 4x.
  const double kLn2 = 0.6931471805599453;
  const double size = std::clamp(1.0 - (std::abs(log_ratio) - kLn2) / kLn2, 0.0, 1.0);
  return static_cast<float>(shape * size);
}

void PoseEstimator::RerankTowardsPrevious(std::vector<Neighbor>* best) const {
  std::vector<std::pair<double, size_t>> score;
  for (size_t i = 0; i < best->size(); ++i) {
    double diff = 0;
    const float* a = db_.angles() + static_cast<size_t>((*best)[i].entry) * kNumDofs;
    for (int d = 0; d < kNumFingerDofs; ++d) diff += std::abs(a[d] - previous_.deg[d]);
    score.push_back({(*best)[i].distance + options_.prior_weight * diff / kNumFingerDofs, i});
  }
  std::sort(score.begin(), score.end());
  std::vector<Neighbor> reranked;
  for (const auto& [s, i] : score) reranked.push_back((*best)[i]);
  *best = std::move(reranked);
}

HandPose PoseEstimator::Result(const QueryViews& views, std::vector<Neighbor>* best) {
  if (Regresses() && BothViewsHaveAHand(views)) {
    return regression_.Predict(db_, views, *best);
  }
  best->resize(std::min<size_t>(best->size(), options_.search.k));
  return Blend(*best);
}

HandPose PoseEstimator::Blend(const std::vector<Neighbor>& best) const {
  HandPose pose;
  const size_t used = options_.blend ? best.size() : 1;
  double total = 0;
  for (size_t i = 0; i < used; ++i) {
    const double w = 1.0 / (1.0 + best[i].distance);
    const float* a = db_.angles() + static_cast<size_t>(best[i].entry) * kNumDofs;
    for (int d = 0; d < kNumDofs; ++d) pose.deg[d] += w * a[d];
    total += w;
  }
  for (double& a : pose.deg) a /= total;
  return pose;
}

PullUnits PoseEstimator::PullOf(const std::vector<Neighbor>& best) const {
  const size_t n = std::min<size_t>(best.size(), options_.refine.prior_neighbours);
  if (n < 2) return UniformPull();
  PullUnits pull;
  for (int d = 0; d < kNumDofs; ++d) {
    double sum = 0, sum2 = 0;
    for (size_t i = 0; i < n; ++i) {
      const double a = db_.angles()[static_cast<size_t>(best[i].entry) * kNumDofs + d];
      sum += a;
      sum2 += a * a;
    }
    const double mean = sum / n;
    const double sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    pull[d] = std::clamp(sd, kMinPullDeg, kMaxPullDeg);
  }
  return pull;
}

void PoseEstimator::Refine(bool parallel, const std::vector<Neighbor>& best, Estimate* e) {
  if (refiner_ == nullptr || observed_[0].empty() || observed_[1].empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  const RefineResult r = refiner_->Refine(observed_, e->raw, parallel, PullOf(best));
  e->raw.deg = r.deg;
  e->fit_before = r.cost_before;
  e->fit_after = r.cost_after;
  e->fit_evaluations = r.evaluations;
  e->times.refine_us = MicrosSince(t0);
}

Estimate PoseEstimator::Finish(const QueryViews& views, double time_s, bool parallel, Estimate e) {
  const auto t0 = std::chrono::steady_clock::now();
  e.note = RefuseViews(e);
  if (!e.note.empty()) return e;  // e.outcome is kRefusedViews
  search_->Search(views, &result_);
  e.times.search_us = MicrosSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  if (!result_.hand || result_.neighbors.empty()) {
    e.outcome = Outcome::kNoMatch;
    e.note = "no database entry has the views";
    e.times.filter_us = MicrosSince(t1);
    return e;
  }
  e.camera = result_.stage1_camera;
  e.candidates = result_.candidates;
  e.widenings = result_.widenings;
  e.exhaustive = result_.exhaustive;
  std::vector<Neighbor> best = result_.neighbors;
  if (options_.prior_weight > 0 && have_previous_) RerankTowardsPrevious(&best);
  e.best_entry = best.front().entry;
  e.distance = best.front().distance;
  e.confidence = Confidence(views, best.front(), &e.area_ratio);
  if (e.confidence < options_.min_confidence) {
    e.outcome = Outcome::kLowConfidence;
    e.note =
        fmt::format("confidence {:.3f} is below {:.3f}", e.confidence, options_.min_confidence);
    e.times.filter_us = MicrosSince(t1);
    return e;
  }
  e.raw = Result(views, &best);
  e.times.filter_us = MicrosSince(t1);
  Refine(parallel, best, &e);
  const auto t2 = std::chrono::steady_clock::now();
  e.pose = filter_.Filter(e.raw, time_s);
  // A non-finite angle (from a database that was not checked, or a filter fed
  // a bad time) must never reach the outputs or the robot.
  const auto finite = [](const HandPose& p) {
    return std::all_of(p.deg.begin(), p.deg.end(), [](double a) { return std::isfinite(a); });
  };
  if (!finite(e.raw) || !finite(e.pose)) {
    filter_.Reset();
    e.outcome = Outcome::kNotFinite;
    e.note = "the estimate is not finite";
    e.times.filter_us += MicrosSince(t2);
    return e;
  }
  e.hand = true;
  e.outcome = Outcome::kHand;
  previous_ = e.pose;
  have_previous_ = true;
  e.times.filter_us += MicrosSince(t2);
  return e;
}

}  // namespace handpose
