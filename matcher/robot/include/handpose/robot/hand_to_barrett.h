// The human hand -> Barrett BH8 mapping: from an estimated pose (its angles and
// the 25 joint positions of forward kinematics) to the four motor targets.
#pragma once

#include <Eigen/Core>
#include <array>

#include "handpose/hand/hand_model.h"
#include "handpose/robot/barrett_mapping.h"

namespace handpose {

struct BarrettTarget {
  MotorCounts counts{};  // clamped to the mapping's ranges
  BarrettJoints joints;  // what the motors hold at those counts (eq. 16-17)
  // Fingertip mode: the scaled human fingertip of each robot finger, robot
  // finger frame (mm), and eq. 18's solution for it before the motor coupling.
  std::array<Eigen::Vector3d, kBarrettFingers> tip_mm{};
  std::array<FingerIk, kBarrettFingers> ik{};
};

class HandToBarrett {
 public:
  // `model` gives the rest pose (each human finger's length and direction).
  HandToBarrett(const BarrettMapping& mapping, const HandModel& model, Handedness hand);

  // `joints`: model.JointPositions(pose, hand) of the same pose.
  BarrettTarget Map(const HandPose& pose,
                    const std::array<Eigen::Vector3d, kNumMeshJoints>& joints) const;

  // Fingertip mode from measured tips (an RGB-D sensor): per human finger
  // (Finger order) its tip relative to its base in the finger's frame (along
  // its open direction, across it, out of the palm; metres) and its straight
  // length. The spread from the tips (eq. 18's theta1) unless the mapping fixes it.
  BarrettTarget MapTips(const std::array<Eigen::Vector3d, kNumFingers>& local_m,
                        const std::array<double, kNumFingers>& length_m) const;

  const BarrettMapping& mapping() const { return mapping_; }

 private:
  // Eq. 18 for robot finger f reaching the scaled human tip `local_m`.
  void FingertipTarget(int f, Eigen::Vector3d local_m, double length_m, BarrettTarget* t) const;
  void SpreadTarget(double spread_deg, BarrettTarget* t) const;
  double FingertipSpreadDeg(const BarrettTarget& t) const;
  struct HumanFingerFrame {
    int base = 0, tip = 0;   // mesh joint indices
    Eigen::Vector3d radial;  // the rest direction in the palm plane (hand frame, unit)
    double length_m = 0;     // base to tip, straight (rest pose)
  };
  // Tip relative to base: (along the rest direction, across it towards +X, out of the palm).
  Eigen::Vector3d Local(const HumanFingerFrame& f,
                        const std::array<Eigen::Vector3d, kNumMeshJoints>& joints) const;

  BarrettMapping mapping_;
  FingerCurve curve_;
  Handedness hand_;
  std::array<HumanFingerFrame, kNumFingers> frames_;
};

}  // namespace handpose
