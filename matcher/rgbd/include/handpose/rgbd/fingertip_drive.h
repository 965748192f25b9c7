// A sensed hand onto the Barrett BH8 through the fingertip mapping (eq. 18),
// as the paper drives it from the thumb, index and middle fingertips relative
// to the palm. The hand's own frame is rebuilt every frame (the palm normal,
// and "up" towards the fingertips); each finger's open direction and length
// come from the first frame with all five tips (the paper's start: an open hand).
#pragma once

#include <array>
#include <optional>

#include "handpose/rgbd/hand_sensor.h"
#include "handpose/robot/hand_to_barrett.h"

namespace handpose {

class FingertipDrive {
 public:
  // `model`: the rest pose gives each finger's share of the palm-to-tip reach.
  // InputError naming the mapping when its mode is not fingertip.
  FingertipDrive(const HandToBarrett& mapper, const HandModel& model, const std::string& source);
  // The motor targets for this hand; nullopt until the open hand was seen, or
  // when a tip the mapping needs is not found (the guard then holds).
  std::optional<BarrettTarget> Map(const SensedHand& hand);
  bool calibrated() const { return calibrated_; }

 private:
  struct Frame {
    Eigen::Vector3d up, across, out;  // hand frame axes in the sensor frame
  };
  static std::optional<Frame> HandFrame(const SensedHand& hand);

  const HandToBarrett& mapper_;
  std::array<double, kNumFingers> base_share_{};  // base's place along palm -> open tip
  bool calibrated_ = false;
  std::array<Eigen::Vector3d, kNumFingers> open_{};  // open tips, hand frame, from the palm
};

}  // namespace handpose
