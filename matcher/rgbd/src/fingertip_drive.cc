#include "handpose/rgbd/fingertip_drive.h"

#include <algorithm>

#include "handpose/core/error.h"

namespace handpose {

FingertipDrive::FingertipDrive(const HandToBarrett& mapper, const HandModel& model,
                               const std::string& source)
    : mapper_(mapper) {
  if (mapper.mapping().mode != MappingMode::kFingertip)
    throw InputError(
        source, "the RGB-D front end drives the robot in fingertip mode only (mode: fingertip)");
  // In the rest pose: how far along the palm-centre-to-tip line each finger's
  // base lies (the rest is the finger's own length).
  const auto j = model.JointPositions(HandPose{}, Handedness::kRight);
  const Eigen::Vector3d palm = (j[0] + j[6] + j[11] + j[16] + j[21]) / 5.0;
  for (int f = 0; f < kNumFingers; ++f) {
    const Eigen::Vector3d tip = j[TipJoint(static_cast<Finger>(f))];
    const Eigen::Vector3d base = j[BaseJoint(static_cast<Finger>(f))];
    base_share_[f] =
        std::clamp((base - palm).dot(tip - palm) / (tip - palm).squaredNorm(), 0.0, 0.9);
  }
}

std::optional<FingertipDrive::Frame> FingertipDrive::HandFrame(const SensedHand& h) {
  Eigen::Vector3d towards = Eigen::Vector3d::Zero();
  for (const Finger f : {Finger::kIndex, Finger::kMiddle, Finger::kRing}) {
    if (const auto& t = h.tips[static_cast<int>(f)]) towards += t->xyz - h.palm.xyz;
  }
  Frame fr;
  fr.out = h.normal;
  fr.up = towards - towards.dot(fr.out) * fr.out;
  if (fr.up.norm() < 1e-3) return std::nullopt;
  fr.up.normalize();
  fr.across = fr.out.cross(fr.up);
  return fr;
}

std::optional<BarrettTarget> FingertipDrive::Map(const SensedHand& h) {
  const auto fr = HandFrame(h);
  if (!fr) return std::nullopt;
  auto in_hand = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - h.palm.xyz;
    return Eigen::Vector3d(d.dot(fr->across), d.dot(fr->up), d.dot(fr->out));
  };
  if (!calibrated_) {
    if (h.found_tips() < kNumFingers) return std::nullopt;
    for (int f = 0; f < kNumFingers; ++f) open_[f] = in_hand(h.tips[f]->xyz);
    calibrated_ = true;
  }
  std::array<Eigen::Vector3d, kNumFingers> local{};
  std::array<double, kNumFingers> length{};
  for (int f = 0; f < kNumFingers; ++f) {
    const Eigen::Vector3d base = base_share_[f] * open_[f];
    length[f] = (open_[f] - base).norm();
    const Eigen::Vector3d radial = Eigen::Vector3d(open_[f].x(), open_[f].y(), 0).normalized();
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(radial);
    const Eigen::Vector3d tip = h.tips[f] ? in_hand(h.tips[f]->xyz) : open_[f];
    const Eigen::Vector3d d = tip - base;
    local[f] = {d.dot(radial), d.dot(across), d.dot(Eigen::Vector3d::UnitZ())};
  }
  for (int f = 0; f < kBarrettFingers; ++f) {
    if (!h.tips[static_cast<int>(mapper_.mapping().fingers[f].human)]) return std::nullopt;
  }
  return mapper_.MapTips(local, length);
}

}  // namespace handpose
