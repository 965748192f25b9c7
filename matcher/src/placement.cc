#include "handpose/matcher/placement.h"

#include <limits>

namespace handpose {

Placement DetectPlacement(PoseEstimator* estimator,
                          const std::vector<std::array<cv::Mat, 2>>& masks) {
  Placement best;
  double best_distance = std::numeric_limits<double>::infinity();
  SearchResult result;
  // The whole database, no stage-1 screening: a wrong flip must not be helped or
  // hurt by where its proportions happen to fall (a one-time cost of a few
  // seconds at most on a 770k database).
  SearchOptions options = estimator->options().search;
  options.k = 1;
  const ExhaustiveSearch search(estimator->database(), options);
  for (int combo = 0; combo < 4; ++combo) {
    const std::array<bool, 2> mirror{(combo & 1) != 0, (combo & 2) != 0};
    estimator->set_mirror(mirror);
    double sum = 0;
    int frames = 0;
    for (const auto& pair : masks) {
      std::array<FeatureStatus, 2> status;
      const QueryViews views = estimator->Views(pair, &status);
      search.Search(views, &result);
      if (!result.hand || result.neighbors.empty()) continue;
      sum += result.neighbors.front().distance;
      ++frames;
    }
    const double mean = frames > 0 ? sum / frames : std::numeric_limits<double>::infinity();
    best.mean_distance[combo] = mean;
    if (mean < best_distance) {
      best_distance = mean;
      best.mirror = mirror;
      best.frames = frames;
    }
  }
  estimator->set_mirror(best.mirror);
  return best;
}

std::string DescribePlacement(const std::array<bool, 2>& mirror) {
  return std::string("camera 0 ") +
         (mirror[0] ? "mirrored (back of the hand)" : "as the database (palm)") + ", camera 1 " +
         (mirror[1] ? "mirrored (thumb side)" : "as the database (little-finger side)");
}

}  // namespace handpose
