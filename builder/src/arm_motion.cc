#include "handpose/builder/arm_motion.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace handpose {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// One key placement, as the numbers that are eased between.
struct ArmKey {
  double swing_x_deg, swing_z_deg;  // the forearm's swing about the rig's X, then Z
  Eigen::Vector3d wrist;            // metres, rig frame
  double flexion_deg;               // the upper arm from the forearm's line
  double azimuth_deg;               // 0: straight back (-Z); 90: to the operator's side
};

ArmKey KeyAt(uint64_t seed, int k) {
  cv::RNG rng(seed * 7919 + static_cast<uint64_t>(k) * 131 + 5);
  ArmKey key;
  key.swing_x_deg = rng.uniform(-20.0, 20.0);
  key.swing_z_deg = rng.uniform(-20.0, 20.0);
  key.wrist = {rng.uniform(-0.04, 0.04), rng.uniform(-0.02, 0.02), rng.uniform(-0.04, 0.04)};
  key.flexion_deg = rng.uniform(15.0, 60.0);
  key.azimuth_deg = rng.uniform(0.0, 90.0);
  return key;
}

ArmPlacement Placement(const ArmKey& key, Handedness hand) {
  ArmPlacement arm;
  const Eigen::Matrix3d swing =
      (Eigen::AngleAxisd(key.swing_z_deg * kDeg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(key.swing_x_deg * kDeg, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  arm.rig_from_hand.linear() = swing;
  arm.rig_from_hand.translation() = key.wrist;
  // The operator's side is -X for a right hand (the thumb, +X, points inwards
  // with the palm towards camera 0), +X for a left one.
  const double side = hand == Handedness::kRight ? -1 : 1;
  const double a = key.azimuth_deg * kDeg, phi = key.flexion_deg * kDeg;
  const Eigen::Vector3d away(side * std::sin(a), 0, -std::cos(a));
  const Eigen::Vector3d along_forearm(0, -1, 0);
  arm.upper_arm_direction = swing * (std::cos(phi) * along_forearm + std::sin(phi) * away);
  return arm;
}

}  // namespace

ArmPlacement ArmMotionAt(uint64_t seed, Handedness hand, double key_position) {
  const int k = static_cast<int>(std::floor(key_position));
  const double t = key_position - k;
  const double s = 0.5 - 0.5 * std::cos(3.14159265358979323846 * t);  // eased
  const ArmKey a = KeyAt(seed, k), b = KeyAt(seed, k + 1);
  const auto mix = [s](double x, double y) { return x + s * (y - x); };
  ArmKey key;
  key.swing_x_deg = mix(a.swing_x_deg, b.swing_x_deg);
  key.swing_z_deg = mix(a.swing_z_deg, b.swing_z_deg);
  key.wrist = a.wrist + s * (b.wrist - a.wrist);
  key.flexion_deg = mix(a.flexion_deg, b.flexion_deg);
  key.azimuth_deg = mix(a.azimuth_deg, b.azimuth_deg);
  return Placement(key, hand);
}

}  // namespace handpose
