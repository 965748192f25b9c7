// The Barrett BH8 hand as numbers: its four motors, the encoder-to-joint
// relation (Gil et al. 2014, eqs. 16-17), the fingertip forward kinematics
// (eq. 19) and inverse kinematics (eq. 18). Shared by the driver that commands a
// hand and the simulator that plays one, so both agree on every constant.
//
// Finger frame (eqs. 18-19), millimetres: origin on the finger's spread axis in
// the palm plane, +z out of the palm on the grasping side, x-y the palm plane
// with theta1 the finger's direction in it. theta2 = 0 lays the inner link flat
// in the palm plane pointing away from the palm; flexing raises it towards +z
// and over the palm, as a human finger flexes from the extended hand.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace handpose {

// Motor order everywhere: fingers F1, F2, F3, then the F1/F2 spread.
enum BarrettMotor { kF1 = 0, kF2 = 1, kF3 = 2, kSpread = 3 };
inline constexpr int kBarrettMotors = 4;
inline constexpr int kBarrettFingers = 3;
using MotorCounts = std::array<int, kBarrettMotors>;

// The BH8-262 as the paper gives it. Spread: the paper prints q4 in [0, 31500]
// and theta1 = q4 / 35, which gives 900 degrees against its own +/-180 limit and
// its `SM 3100` home command; the firmware's 0-3150 counts over 180 degrees
// (17.5 counts per degree) agrees with both the limit and the command.
struct BarrettSpec {
  double l1_mm = 50, l2_mm = 70, l3_mm = 56;  // spread axis to knuckle, inner link, outer link
  double inner_counts_per_deg = 125;          // eq. 16: theta2 = q / 125
  double outer_counts_per_deg = 375;          // eq. 16: theta3 = q / 375 (coupled)
  double spread_counts_per_deg = 17.5;
  double inner_offset_deg = 2.46;  // eq. 17: the fingers cannot stretch completely
  double outer_offset_deg = 50;
  int finger_max_counts = 17500;
  int spread_max_counts = 3150;
  double base_radius_mm = 25;  // F1/F2 spread axes and F3's base from the palm centre

  int MaxCounts(int motor) const {
    return motor == kSpread ? spread_max_counts : finger_max_counts;
  }
};

struct FingerJoints {
  double inner_deg = 0;  // theta2 (offset included)
  double outer_deg = 0;  // theta3, relative to the inner link (offset included)
};

// The joint angles the motors hold when nothing blocks the fingers.
struct BarrettJoints {
  double spread_deg = 0;  // each of F1 and F2 turned this far, in opposite senses
  std::array<FingerJoints, kBarrettFingers> fingers{};
};

BarrettJoints JointsFromCounts(const MotorCounts& counts, const BarrettSpec& spec = {});
// The joint angles a finger motor holds (fractional counts: a motor on its way),
// and back from the inner one (clamped to the motor's range).
double InnerDegFromCounts(double counts, const BarrettSpec& spec = {});
double OuterDegFromCounts(double counts, const BarrettSpec& spec = {});
int CountsFromInnerDeg(double inner_deg, const BarrettSpec& spec = {});
double SpreadDegFromCounts(int counts, const BarrettSpec& spec = {});
int CountsFromSpreadDeg(double spread_deg, const BarrettSpec& spec = {});

// Eq. 19 (eq. 20 is the same point with theta1 taken past +/-90 degrees; atan2
// in FingertipIk makes the one form enough). Angles in degrees, result in mm.
Eigen::Vector3d FingertipPosition(double theta1_deg, double theta2_deg, double theta3_deg,
                                  const BarrettSpec& spec = {});

struct FingerIk {
  double theta1_deg = 0, theta2_deg = 0, theta3_deg = 0;
  bool reachable = true;  // false: the point was beyond reach, and the chain points at it
};
// Eq. 18 with the elbow bent towards +z, the way the finger curls.
FingerIk FingertipIk(const Eigen::Vector3d& tip_mm, const BarrettSpec& spec = {});

// A finger motor drives both of its joints (eq. 16), so its tip moves on one
// curve in the finger plane. The curve is tabulated once, every count.
class FingerCurve {
 public:
  explicit FingerCurve(const BarrettSpec& spec = {});
  // The motor count whose tip comes nearest to the point (radial distance from
  // the spread axis, height), mm.
  int Nearest(const Eigen::Vector2d& radial_height_mm) const;
  const Eigen::Vector2d& Tip(int counts) const { return tips_[counts]; }

 private:
  std::vector<Eigen::Vector2d> tips_;  // [counts] -> (radial, height), mm
};

// Radial direction (degrees in the palm plane, 0 = +x, 90 = +y) and spread-axis
// position (mm) of each finger at a spread angle. At spread 0, F1 and F2 lie side
// by side facing F3; at 60 the three are 120 degrees apart; at 90 F1 and F2 face
// each other; at 180 they are in line with F3.
double FingerDirectionDeg(int finger, double spread_deg);
Eigen::Vector2d FingerBaseMm(int finger, const BarrettSpec& spec = {});

}  // namespace handpose
