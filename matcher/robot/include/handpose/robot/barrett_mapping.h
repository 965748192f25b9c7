// How the estimated human hand drives a Barrett BH8: a config file (YAML,
// format handpose-robot-mapping, documented in docs/robot.md) saying which human
// finger drives which robot finger, how, how far, and the safety limits.
#pragma once

#include <array>
#include <string>

#include "handpose/barrett/barrett_hand.h"
#include "handpose/hand/fingers.h"

namespace handpose {

enum class MappingMode {
  kFingertip,  // fingertip positions relative to the palm, scaled, eq. 18 (Gil et al.)
  kDirect,     // the finger's flexion angles, as a fraction of their range
};

struct CountRange {
  int min = 0, max = 0;
};

struct FingerMapping {
  Finger human = Finger::kIndex;
  // Fingertip mode: the human finger's reach is scaled to the robot finger's
  // (l2 + l3) and then by this. Direct mode: the flexion fraction is multiplied by it.
  double scale = 1.0;
  CountRange counts{0, 17500};
};

enum class SpreadSource {
  kHumanSpread,  // scale x (index spread - middle spread), the estimated angles
  kFingertips,   // eq. 18's theta1 of the F1 and F2 targets (as the paper)
  kFixed,        // fixed_deg, whatever the hand does
};

struct SpreadMapping {
  SpreadSource source = SpreadSource::kHumanSpread;
  double scale = 3.0;
  double fixed_deg = 0;
  CountRange counts{0, 3150};
};

struct SafetyOptions {
  double max_finger_speed = 17500;  // counts per second (the BH8 closes in about 1 s)
  double max_spread_speed = 3150;
  // Tracking lost (no hand) or confidence under min_confidence for longer than
  // this: the watchdog holds the pose or opens the hand.
  double watchdog_timeout_s = 0.5;
  double min_confidence = 0.05;
  bool open_when_lost = false;  // false: hold
  void Check(const std::string& source) const;
};

struct BarrettMapping {
  MappingMode mode = MappingMode::kFingertip;
  std::array<FingerMapping, kBarrettFingers> fingers{
      FingerMapping{Finger::kIndex, 1.0, {0, 17500}},
      FingerMapping{Finger::kMiddle, 1.0, {0, 17500}},
      FingerMapping{Finger::kThumb, 1.0, {0, 17500}}};
  SpreadMapping spread;
  SafetyOptions safety;
  BarrettSpec spec;

  // Throws InputError naming `source` and the offending key.
  void Check(const std::string& source) const;
  // Reads and checks a mapping file; errors name the file, the line and the key.
  static BarrettMapping Load(const std::string& path);
  static BarrettMapping Parse(const std::string& yaml, const std::string& source);
  CountRange Range(int motor) const {
    return motor == kSpread ? spread.counts : fingers[motor].counts;
  }
};

}  // namespace handpose
