// The One Euro filter (Casiez, Roussel and Vogel, CHI 2012) on each joint angle:
// a low-pass filter whose cut-off rises with the speed of the signal, so that a
// still hand does not jitter and a moving one lags little. The paper proposes a
// Kalman, FIR or moving-average filter for the same purpose; One Euro needs no
// motion model and has two intuitive knobs.
#pragma once

#include <array>

#include "handpose/hand/hand_pose.h"

namespace handpose {

struct FilterOptions {
  bool enabled = true;
  double min_cutoff_hz = 1.5;  // cut-off at rest: lower is smoother
  double beta = 0.02;          // cut-off rise per degree/second: higher lags less
  double derivative_cutoff_hz = 1.0;
  void Check() const;  // throws InputError
};

class PoseFilter {
 public:
  explicit PoseFilter(const FilterOptions& options = {});
  // Filters a pose at time t (seconds, increasing). The first pose passes as is.
  HandPose Filter(const HandPose& pose, double t);
  void Reset() { started_ = false; }

 private:
  FilterOptions options_;
  bool started_ = false;
  double last_t_ = 0;
  std::array<double, kNumDofs> x_{}, dx_{};
};

}  // namespace handpose
