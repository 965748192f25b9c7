#include "handpose/matcher/placement.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

namespace handpose {
namespace {

std::array<bool, 2> MirrorOf(int combo) { return {(combo & 1) != 0, (combo & 2) != 0}; }

}  // namespace

Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<std::array<cv::Mat, 2>>& masks) {
  Placement p;
  p.mirror = options.mirror;
  std::array<int, 4> frames{};  // per candidate, the pairs with a match
  SearchResult result;
  // The nearest entry in the whole database, no stage-1 screening: a wrong flip
  // must not be helped or hurt by where its proportions happen to fall. Pairs
  // with both views through the cell index's graph (the exact nearest for all
  // 1,000 natural queries of bench_search; for a wrong flip's unlikely views it
  // can only come out farther, which does not favour that flip), pairs with one
  // view against every entry.
  SearchOptions search_options = options.search;
  search_options.k = 1;
  const GraphSearch graph(db, search_options);
  const ExhaustiveSearch every_entry(db, search_options);
  for (int combo = 0; combo < 4; ++combo) {
    EstimatorOptions o = options;
    o.mirror = MirrorOf(combo);
    PoseEstimator estimator(db, o);
    double sum = 0;
    for (const auto& pair : masks) {
      std::array<FeatureStatus, 2> status;
      const QueryViews views = estimator.Views(pair, &status);
      const bool both = views[0].status == 0 && views[1].status == 0;
      (both ? static_cast<const PoseSearch&>(graph) : every_entry).Search(views, &result);
      if (!result.hand || result.neighbors.empty()) continue;
      sum += result.neighbors.front().distance;
      ++frames[combo];
    }
    p.mean_distance[combo] =
        frames[combo] > 0 ? sum / frames[combo] : std::numeric_limits<double>::infinity();
  }
  const std::array<double, 4>& d = p.mean_distance;
  const int best = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
  if (!std::isfinite(d[best])) return p;
  double second = std::numeric_limits<double>::infinity();
  for (int combo = 0; combo < 4; ++combo) {
    if (combo != best) second = std::min(second, d[combo]);
  }
  p.frames = frames[best];
  p.margin = d[best] > 0 ? (second - d[best]) / d[best] : std::numeric_limits<double>::infinity();
  p.decided = p.margin >= kMinPlacementMargin;
  if (p.decided) p.mirror = MirrorOf(best);
  return p;
}

Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<StereoFrame>& frames,
                          const std::array<BackgroundModel, 2>& background) {
  PoseEstimator extractor(db, options);
  extractor.SetBackground(background);
  std::vector<std::array<cv::Mat, 2>> masks;
  for (const StereoFrame& f : frames) {
    if (!f.usable) continue;
    std::array<cv::Mat, 2> m;
    extractor.Masks(f.images, &m);
    masks.push_back(m);
  }
  return DetectPlacement(db, options, masks);
}

std::array<bool, 2> CameraFlips(const std::array<bool, 2>& far_side, Handedness hand) {
  const bool left = hand == Handedness::kLeft;
  return {far_side[0] != left, far_side[1] != left};
}

std::string DescribePlacement(const std::array<bool, 2>& mirror) {
  return std::string("camera 0 ") +
         (mirror[0] ? "mirrored (back of the hand)" : "as the database (palm)") + ", camera 1 " +
         (mirror[1] ? "mirrored (thumb side)" : "as the database (little-finger side)");
}

std::string DescribeDetectedPlacement(const Placement& p) {
  const std::string distances =
      fmt::format("mean match distances {:.1f} {:.1f} {:.1f} {:.1f}", p.mean_distance[0],
                  p.mean_distance[1], p.mean_distance[2], p.mean_distance[3]);
  if (p.frames == 0) {
    return fmt::format("placement: no hand in the first frames to tell it from; keeping {}",
                       DescribePlacement(p.mirror));
  }
  if (!p.decided) {
    return fmt::format(
        "placement: the {} frames do not tell it (margin {:.0f}% < {:.0f}%; {}); keeping {} "
        "(set --placement fixed and --mirror0/--mirror1 to choose)",
        p.frames, 100 * p.margin, 100 * kMinPlacementMargin, distances,
        DescribePlacement(p.mirror));
  }
  return fmt::format("placement from {} frames: {} (margin {:.0f}%; {})", p.frames,
                     DescribePlacement(p.mirror), 100 * p.margin, distances);
}

}  // namespace handpose
