#include "handpose/robot/hand_to_barrett.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;

int Clamp(double counts, const CountRange& r) {
  return static_cast<int>(std::lround(std::clamp(counts, double(r.min), double(r.max))));
}

// A right hand's coordinates: the left hand is its mirror image in x.
Eigen::Vector3d Righted(const Eigen::Vector3d& p, Handedness hand) {
  return hand == Handedness::kLeft ? Eigen::Vector3d(-p.x(), p.y(), p.z()) : p;
}

}  // namespace

HandToBarrett::HandToBarrett(const BarrettMapping& mapping, const HandModel& model, Handedness hand)
    : mapping_(mapping), curve_(mapping.spec), hand_(hand) {
  const auto rest = model.JointPositions(HandPose{}, Handedness::kRight);
  for (int f = 0; f < 5; ++f) {
    HumanFingerFrame& fr = frames_[f];
    fr.base = BaseJoint(static_cast<Finger>(f));
    fr.tip = TipJoint(static_cast<Finger>(f));
    const Eigen::Vector3d d = rest[fr.tip] - rest[fr.base];
    fr.length_m = d.norm();
    fr.radial = Eigen::Vector3d(d.x(), d.y(), 0).normalized();
  }
}

Eigen::Vector3d HandToBarrett::Local(const HumanFingerFrame& f,
                                     const std::array<Eigen::Vector3d, kNumMeshJoints>& j) const {
  const Eigen::Vector3d d = Righted(j[f.tip], hand_) - Righted(j[f.base], hand_);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d across = up.cross(f.radial);
  return {d.dot(f.radial), d.dot(across), d.dot(up)};
}

void HandToBarrett::FingertipTarget(int f, Eigen::Vector3d local, double length_m,
                                    BarrettTarget* t) const {
  const FingerMapping& fm = mapping_.fingers[f];
  const BarrettSpec& spec = mapping_.spec;
  // Scale the human finger's reach onto the robot finger's (knuckle to tip),
  // then place it beyond the robot's spread-axis-to-knuckle link.
  local *= 1000.0 * fm.scale * (spec.l2_mm + spec.l3_mm) / (length_m * 1000.0);
  if (fm.human == Finger::kThumb) {
    // The thumb curls across the palm as much as out of it: both are its
    // closing, the height of the robot finger's curl.
    local = {local.x(), 0.0, std::hypot(local.y(), local.z())};
  }
  t->tip_mm[f] = {spec.l1_mm + local.x(), local.y(), local.z()};
  t->ik[f] = FingertipIk(t->tip_mm[f], spec);
  const Eigen::Vector2d in_plane(std::hypot(t->tip_mm[f].x(), t->tip_mm[f].y()), t->tip_mm[f].z());
  t->counts[f] = Clamp(curve_.Nearest(in_plane), fm.counts);
}

double HandToBarrett::FingertipSpreadDeg(const BarrettTarget& t) const {
  // Local y is "across" = out-of-palm x radial, which for a finger pointing
  // along +Y is the little-finger side: the index tip moving to the thumb
  // side (theta1 < 0) and the middle tip moving away from it (theta1 > 0)
  // both open the hand, as both of F1 and F2 turning away from each other do.
  return mapping_.spread.scale * 0.5 * (t.ik[kF2].theta1_deg - t.ik[kF1].theta1_deg);
}

void HandToBarrett::SpreadTarget(double spread_deg, BarrettTarget* t) const {
  t->counts[kSpread] =
      Clamp(spread_deg * mapping_.spec.spread_counts_per_deg, mapping_.spread.counts);
  t->joints = JointsFromCounts(t->counts, mapping_.spec);
}

BarrettTarget HandToBarrett::Map(const HandPose& pose,
                                 const std::array<Eigen::Vector3d, kNumMeshJoints>& joints) const {
  const BarrettMapping& m = mapping_;
  BarrettTarget t;
  for (int f = 0; f < kBarrettFingers; ++f) {
    const FingerMapping& fm = m.fingers[f];
    if (m.mode == MappingMode::kFingertip) {
      const HumanFingerFrame& fr = frames_[static_cast<int>(fm.human)];
      FingertipTarget(f, Local(fr, joints), fr.length_m, &t);
    } else {
      double sum = 0, range = 0;
      for (const Dof d : FlexionDofs(fm.human)) {
        sum += std::max(0.0, pose[d]);
        range += DofTable()[static_cast<int>(d)].max_deg;
      }
      t.counts[f] = Clamp(fm.scale * sum / range * m.spec.finger_max_counts, fm.counts);
    }
  }
  double spread_deg = m.spread.fixed_deg;
  switch (m.spread.source) {
    case SpreadSource::kFixed:
      break;
    case SpreadSource::kHumanSpread:
      spread_deg = m.spread.scale * (pose[Dof::kIndexSpread] - pose[Dof::kMiddleSpread]);
      break;
    case SpreadSource::kFingertips:
      spread_deg = m.mode == MappingMode::kFingertip ? FingertipSpreadDeg(t) : 0;
      break;
  }
  SpreadTarget(spread_deg, &t);
  return t;
}

BarrettTarget HandToBarrett::MapTips(const std::array<Eigen::Vector3d, kNumFingers>& local_m,
                                     const std::array<double, kNumFingers>& length_m) const {
  HANDPOSE_CHECK(mapping_.mode == MappingMode::kFingertip);
  BarrettTarget t;
  for (int f = 0; f < kBarrettFingers; ++f) {
    const int human = static_cast<int>(mapping_.fingers[f].human);
    FingertipTarget(f, local_m[human], length_m[human], &t);
  }
  SpreadTarget(mapping_.spread.source == SpreadSource::kFixed ? mapping_.spread.fixed_deg
                                                              : FingertipSpreadDeg(t),
               &t);
  return t;
}

}  // namespace handpose
