#include "handpose/barrett/barrett_hand.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

int ClampCounts(double counts, int max) {
  return static_cast<int>(std::lround(std::clamp(counts, 0.0, static_cast<double>(max))));
}

}  // namespace

double InnerDegFromCounts(double counts, const BarrettSpec& spec) {
  return counts / spec.inner_counts_per_deg + spec.inner_offset_deg;
}

double OuterDegFromCounts(double counts, const BarrettSpec& spec) {
  return counts / spec.outer_counts_per_deg + spec.outer_offset_deg;
}

int CountsFromInnerDeg(double inner_deg, const BarrettSpec& spec) {
  return ClampCounts((inner_deg - spec.inner_offset_deg) * spec.inner_counts_per_deg,
                     spec.finger_max_counts);
}

double SpreadDegFromCounts(int counts, const BarrettSpec& spec) {
  return counts / spec.spread_counts_per_deg;
}

int CountsFromSpreadDeg(double spread_deg, const BarrettSpec& spec) {
  return ClampCounts(spread_deg * spec.spread_counts_per_deg, spec.spread_max_counts);
}

BarrettJoints JointsFromCounts(const MotorCounts& counts, const BarrettSpec& spec) {
  BarrettJoints j;
  j.spread_deg = SpreadDegFromCounts(counts[kSpread], spec);
  for (int f = 0; f < kBarrettFingers; ++f) {
    j.fingers[f].inner_deg = InnerDegFromCounts(counts[f], spec);
    j.fingers[f].outer_deg = OuterDegFromCounts(counts[f], spec);
  }
  return j;
}

Eigen::Vector3d FingertipPosition(double theta1_deg, double theta2_deg, double theta3_deg,
                                  const BarrettSpec& spec) {
  const double t1 = theta1_deg * kRad, t2 = theta2_deg * kRad, t23 = t2 + theta3_deg * kRad;
  const double reach = spec.l1_mm + spec.l2_mm * std::cos(t2) + spec.l3_mm * std::cos(t23);
  return {std::cos(t1) * reach, std::sin(t1) * reach,
          spec.l2_mm * std::sin(t2) + spec.l3_mm * std::sin(t23)};
}

FingerIk FingertipIk(const Eigen::Vector3d& tip, const BarrettSpec& spec) {
  FingerIk ik;
  ik.theta1_deg = std::atan2(tip.y(), tip.x()) / kRad;
  const double r = std::hypot(tip.x(), tip.y()) - spec.l1_mm;
  const double z = tip.z();
  const double l2 = spec.l2_mm, l3 = spec.l3_mm;
  double c3 = (r * r + z * z - l2 * l2 - l3 * l3) / (2 * l2 * l3);
  if (c3 > 1 || c3 < -1) {
    ik.reachable = false;
    c3 = std::clamp(c3, -1.0, 1.0);
  }
  const double t3 = std::acos(c3);
  ik.theta3_deg = t3 / kRad;
  ik.theta2_deg = (std::atan2(z, r) - std::atan2(l3 * std::sin(t3), l2 + l3 * std::cos(t3))) / kRad;
  return ik;
}

FingerCurve::FingerCurve(const BarrettSpec& spec) : tips_(spec.finger_max_counts + 1) {
  for (int q = 0; q <= spec.finger_max_counts; ++q) {
    const BarrettJoints j = JointsFromCounts({q, 0, 0, 0}, spec);
    const Eigen::Vector3d p =
        FingertipPosition(0, j.fingers[0].inner_deg, j.fingers[0].outer_deg, spec);
    tips_[q] = {p.x(), p.z()};
  }
}

int FingerCurve::Nearest(const Eigen::Vector2d& target) const {
  // The curve is smooth and short (0.2 mm per 10 counts at the tip): a coarse
  // pass then a fine one round its best is exact and, unlike a descent, cannot
  // stop in a local minimum.
  constexpr int kCoarse = 50;
  const int last = static_cast<int>(tips_.size()) - 1;
  int best = 0;
  double best_d = (tips_[0] - target).squaredNorm();
  for (int q = kCoarse; q <= last; q += kCoarse) {
    const double d = (tips_[q] - target).squaredNorm();
    if (d < best_d) best_d = d, best = q;
  }
  const int lo = std::max(0, best - kCoarse), hi = std::min(last, best + kCoarse);
  for (int q = lo; q <= hi; ++q) {
    const double d = (tips_[q] - target).squaredNorm();
    if (d < best_d) best_d = d, best = q;
  }
  return best;
}

double FingerDirectionDeg(int finger, double spread_deg) {
  HANDPOSE_CHECK(finger >= 0 && finger < kBarrettFingers);
  if (finger == kF3) return 270;
  return finger == kF1 ? 90 - spread_deg : 90 + spread_deg;
}

Eigen::Vector2d FingerBaseMm(int finger, const BarrettSpec& spec) {
  HANDPOSE_CHECK(finger >= 0 && finger < kBarrettFingers);
  const double r = spec.base_radius_mm;
  if (finger == kF3) return {0, -r};
  return {finger == kF1 ? r : -r, r};
}

}  // namespace handpose
