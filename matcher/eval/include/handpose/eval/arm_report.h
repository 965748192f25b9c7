// Errors of the arm pose (handmatch run --arm) against a clip's ground truth
// (handdb clip --arm): per frame the wrist's and the elbow's distance, the
// angle between the true and estimated forearm (wrist vector) and upper arm
// (elbow vector); medians as the targets are stated, means and the share of
// frames with an arm pose. The baseline is what a user without the arm pose
// has: the hand where the database has it (the wrist at the rig's origin, the
// forearm straight down).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace handpose {

// One frame's arm, as the truth or an estimate has it (rig frame, metres).
struct ArmRecord {
  Eigen::Vector3d wrist, elbow, wrist_vector;
  std::optional<Eigen::Vector3d> elbow_vector;
  // The hand frame's rotation in the rig frame ("placement"), when the line has it.
  std::optional<Eigen::Quaterniond> hand_rotation;
};

// frame -> arm, for the frames with an arm in the file (truth: hand in view;
// estimate: "arm" found), with the "placement" rotation when the line has
// one. Throws InputError naming the file and line.
std::map<long long, ArmRecord> ReadArms(const std::string& path);

struct ArmErrorStats {
  double median = 0, mean = 0, p90 = 0;
  size_t count = 0;
};

class ArmReport {
 public:
  void Add(const ArmRecord& truth, const ArmRecord* estimate);  // nullptr: no arm pose
  size_t frames() const { return frames_; }
  size_t found() const { return wrist_m_.size(); }
  // Over the frames with an arm pose: metres for positions, degrees for vectors.
  ArmErrorStats Wrist() const { return Stats(wrist_m_); }
  ArmErrorStats Elbow() const { return Stats(elbow_m_); }
  ArmErrorStats Forearm() const { return Stats(forearm_deg_); }
  ArmErrorStats UpperArm() const { return Stats(upper_deg_); }
  // The hand's placement: the angle of the rotation between the true and the
  // estimated hand frame, where both have one.
  ArmErrorStats HandRotation() const { return Stats(rotation_deg_); }
  // The baseline's, over every frame.
  ArmErrorStats BaselineWrist() const { return Stats(baseline_wrist_m_); }
  ArmErrorStats BaselineElbow() const { return Stats(baseline_elbow_m_); }
  ArmErrorStats BaselineForearm() const { return Stats(baseline_forearm_deg_); }
  std::string Table() const;
  std::string Json() const;

 private:
  static ArmErrorStats Stats(std::vector<double> values);
  size_t frames_ = 0;
  std::vector<double> wrist_m_, elbow_m_, forearm_deg_, upper_deg_, rotation_deg_;
  std::vector<double> baseline_wrist_m_, baseline_elbow_m_, baseline_forearm_deg_;
};

}  // namespace handpose
