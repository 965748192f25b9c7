#include "handpose/matcher/temporal_filter.h"

#include <fmt/format.h>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

double Alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2 * 3.14159265358979323846 * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

void FilterOptions::Check() const {
  if (!(min_cutoff_hz > 0) || !(derivative_cutoff_hz > 0) || !(beta >= 0)) {
    throw InputError("filter", fmt::format("cut-offs must be positive and beta non-negative "
                                           "(min cut-off {}, beta {}, derivative cut-off {})",
                                           min_cutoff_hz, beta, derivative_cutoff_hz));
  }
}

PoseFilter::PoseFilter(const FilterOptions& options) : options_(options) { options_.Check(); }

HandPose PoseFilter::Filter(const HandPose& pose, double t) {
  if (!options_.enabled) return pose;
  if (!started_ || t <= last_t_) {
    // First pose, or time went backwards (a new clip): start over.
    x_ = pose.deg;
    dx_.fill(0);
    started_ = true;
    last_t_ = t;
    return pose;
  }
  const double dt = t - last_t_;
  last_t_ = t;
  HandPose out;
  const double a_d = Alpha(options_.derivative_cutoff_hz, dt);
  for (int d = 0; d < kNumDofs; ++d) {
    const double raw_dx = (pose.deg[d] - x_[d]) / dt;
    dx_[d] += a_d * (raw_dx - dx_[d]);
    const double cutoff = options_.min_cutoff_hz + options_.beta * std::abs(dx_[d]);
    x_[d] += Alpha(cutoff, dt) * (pose.deg[d] - x_[d]);
    out.deg[d] = x_[d];
  }
  return out;
}

}  // namespace handpose
