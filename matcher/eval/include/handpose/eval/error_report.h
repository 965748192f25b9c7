// Errors of estimated angles against ground truth, per DOF: mean (signed, as the
// paper reports it), standard deviation, mean absolute error, 95th percentile;
// and the same for a baseline that always answers the mean true pose (the
// truth's own mean: `handmatch eval` also compares with the database's mean pose).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "handpose/hand/hand_pose.h"

namespace handpose {

struct DofErrorStats {
  double mean = 0, sd = 0, mae = 0, p95 = 0;
  double baseline_mae = 0;  // always answering the mean true angle
};

class ErrorReport {
 public:
  // One frame: the truth, and the estimate when the hand was found.
  void Add(const HandPose& truth, const HandPose* estimate);
  size_t frames() const { return truths_.size(); }
  size_t found() const { return found_; }
  std::array<DofErrorStats, kNumDofs> Stats() const;
  double FingerMae() const;  // mean over the 18 finger DOFs
  double FingerBaselineMae() const;
  std::string Table() const;  // a text table, one DOF a row
  std::string Json() const;
  // The errors of one DOF, frame by frame (NaN where no hand was found).
  std::vector<double> Errors(int dof) const;
  const std::vector<HandPose>& truths() const { return truths_; }
  const std::vector<HandPose>& estimates() const { return estimates_; }
  const std::vector<bool>& found_flags() const { return found_flags_; }

 private:
  std::vector<HandPose> truths_, estimates_;
  std::vector<bool> found_flags_;
  size_t found_ = 0;
};

// Reads ground_truth.jsonl (handdb clip) into frame -> pose. Throws InputError.
std::map<long long, HandPose> ReadGroundTruth(const std::string& path);
// Reads a handmatch JSONL estimate into frame -> pose (frames without a hand: absent).
std::map<long long, HandPose> ReadEstimate(const std::string& path, std::vector<long long>* frames);

}  // namespace handpose
