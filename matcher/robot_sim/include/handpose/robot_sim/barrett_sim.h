// A simulated Barrett BH8: the MJCF hand of models/robots/ in MuJoCo, with the
// four motors the real hand has. Each finger motor drives both joints of its
// finger through the fixed ratio of eq. 16; when the inner link is blocked the
// breakaway clutch lets the motor go on closing the outer link alone, and when
// the outer link is blocked too the motor stalls (the real hand's behaviour
// around an object). The spread motor turns F1 and F2 together.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "handpose/barrett/barrett_hand.h"

struct mjModel_;
struct mjData_;

namespace handpose {

struct SimObject {
  bool present = false;  // false: parked away from the hand
  double radius_m = 0.035;
  double half_length_m = 0.07;
  double mass_kg = 0.15;
};

struct MotorState {
  double counts = 0;  // the motor's encoder
  int target = 0;
  bool moving = false;
  bool stalled = false;          // the last motion ended blocked short of its target
  double stall_time = 0;         // seconds blocked in the current motion
  double breakaway_counts = -1;  // >= 0: the inner link is held since this count
};

class BarrettSim {
 public:
  // Loads the MJCF (throws InputError naming the file), homes nothing: the hand
  // starts open (all motors at 0), as after power-up.
  BarrettSim(const std::string& mjcf_path, const SimObject& object, const BarrettSpec& spec = {});
  ~BarrettSim();
  BarrettSim(const BarrettSim&) = delete;
  BarrettSim& operator=(const BarrettSim&) = delete;

  // Starts moving the motors marked in `motors` towards `counts` (clamped to
  // their range) at the motor speed.
  void Move(const std::array<bool, kBarrettMotors>& motors, const MotorCounts& counts);
  // Stops every motor where it is (the link to the host dropped).
  void Stop();
  // Switches the marked motors off (the T command): their joints go limp until
  // the next motion command for them.
  void Release(const std::array<bool, kBarrettMotors>& motors);
  // True while any marked motor is still moving.
  bool Moving(const std::array<bool, kBarrettMotors>& motors) const;

  // Advances physics and motors by `seconds` (in steps of the model's timestep).
  void Advance(double seconds);

  double time() const;
  const BarrettSpec& spec() const { return spec_; }
  MotorCounts Counts() const;
  const MotorState& motor(int m) const { return motors_[m]; }
  BarrettJoints Joints() const;            // the joints as simulated (degrees)
  Eigen::Vector3d ObjectPosition() const;  // metres, world
  // A fingertip in the hand frame (barrett_hand.h: palm face z = 0, +z out of
  // the palm), millimetres: what eq. 19 predicts from the joint angles.
  Eigen::Vector3d TipInHandMm(int finger) const;
  // True when each finger touches the object.
  std::array<bool, kBarrettFingers> FingerContacts() const;
  // Lifts the hand (its mocap body) by `metres` over `seconds`.
  void Lift(double metres, double seconds);
  double hand_height() const;

  // An offscreen render of the scene (MuJoCo's renderer on an OSMesa context).
  cv::Mat Render(int width, int height);

  static constexpr double kFingerSpeed = 17500.0 / 1.0;  // counts per second (BH8: ~1 s to close)
  static constexpr double kSpreadSpeed = 3150.0 / 1.2;

 private:
  void StepMotors(double dt);

  BarrettSpec spec_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::array<MotorState, kBarrettMotors> motors_{};
  std::array<int, kBarrettFingers> inner_qpos_{}, outer_qpos_{};
  int spread_qpos_ = 0, object_body_ = 0, hand_mocap_ = 0, hand_body_ = 0;
  std::array<int, kBarrettFingers> tip_site_{};
  std::array<int, kBarrettFingers> inner_act_{}, outer_act_{};
  std::array<double, 7> servo_kp_{};  // each actuator's gain, to switch it back on
  int spread_act_ = 0;
  double lift_from_ = 0, lift_to_ = 0, lift_start_ = -1, lift_seconds_ = 1;
  struct Renderer;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace handpose
