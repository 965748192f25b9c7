// The matcher's output, one record per frame pair: a JSON line (.jsonl, or "-"
// for standard output) or a CSV row (.csv). docs/matcher.md lists the fields.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <string>

#include "handpose/hand/hand_model.h"
#include "handpose/matcher/pose_estimator.h"
#include "handpose/robot/robot_output.h"

namespace handpose {

struct FrameRecord {
  long long frame = 0;
  double time_s = 0;
  const Estimate* estimate = nullptr;
  std::array<Eigen::Vector3d, kNumMeshJoints> joints;  // valid when estimate->hand
  double latency_us = 0;
  std::string note;                   // why there is no estimate; empty when there is one
  const RobotFrame* robot = nullptr;  // with --robot: what was sent (JSON lines only)
};

class ResultWriter {
 public:
  explicit ResultWriter(const std::string& path);  // throws InputError
  ~ResultWriter();
  void Write(const FrameRecord& r);

 private:
  std::string path_;
  std::FILE* out_ = nullptr;
  bool csv_ = false;
};

}  // namespace handpose
