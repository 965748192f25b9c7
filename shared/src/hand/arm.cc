#include "handpose/hand/arm.h"

#include <cmath>

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPastShoulder = 0.40;  // metres of tube beyond the shoulder (unscaled)
constexpr double kElbowRadius = 0.040;  // the upper arm at the elbow, and the ball there
constexpr double kShoulderRadius = 0.050;

// Two unit vectors perpendicular to `axis` and to each other.
void Perpendiculars(const Eigen::Vector3d& axis, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  const Eigen::Vector3d any =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *u = axis.cross(any).normalized();
  *v = axis.cross(*u);
}

uint32_t AddVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, PosedMesh* mesh) {
  mesh->positions.push_back(p.cast<float>());
  mesh->normals.push_back(n.normalized().cast<float>());
  return static_cast<uint32_t>(mesh->positions.size() - 1);
}

// A closed tapering tube from a (radius ra) to b (radius rb), counter-clockwise
// seen from outside.
void AddTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
             PosedMesh* mesh) {
  constexpr int kRings = 8, kSegments = 24;
  const Eigen::Vector3d axis = (b - a).normalized();
  Eigen::Vector3d u, v;
  Perpendiculars(axis, &u, &v);
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size());
  for (int r = 0; r < kRings; ++r) {
    const double t = static_cast<double>(r) / (kRings - 1);
    const Eigen::Vector3d centre = a + t * (b - a);
    const double radius = ra + t * (rb - ra);
    for (int s = 0; s < kSegments; ++s) {
      const double angle = 2 * kPi * s / kSegments;
      const Eigen::Vector3d out = std::cos(angle) * u + std::sin(angle) * v;
      AddVertex(centre + radius * out, out, mesh);
    }
  }
  auto& idx = mesh->indices;
  for (int r = 0; r + 1 < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t p = first + r * kSegments + s;
      const uint32_t q = first + r * kSegments + (s + 1) % kSegments;
      // u x v = axis, so the angle turns counter-clockwise round the axis and
      // (p, q, p + ring) faces out.
      idx.insert(idx.end(), {p, q, p + kSegments, q, q + kSegments, p + kSegments});
    }
  }
  for (const bool far_end : {false, true}) {
    const uint32_t ring = first + (far_end ? (kRings - 1) * kSegments : 0);
    const uint32_t cap = AddVertex(far_end ? b : a, far_end ? axis : -axis, mesh);
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t p = ring + s, q = ring + (s + 1) % kSegments;
      if (far_end)
        idx.insert(idx.end(), {cap, p, q});
      else
        idx.insert(idx.end(), {cap, q, p});
    }
  }
}

// A ball (a UV sphere), counter-clockwise seen from outside.
void AddBall(const Eigen::Vector3d& centre, double radius, PosedMesh* mesh) {
  constexpr int kStacks = 10, kSlices = 20;
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size());
  for (int i = 0; i <= kStacks; ++i) {
    const double theta = kPi * i / kStacks;  // from +Z down to -Z
    for (int j = 0; j < kSlices; ++j) {
      const double phi = 2 * kPi * j / kSlices;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      AddVertex(centre + radius * n, n, mesh);
    }
  }
  auto& idx = mesh->indices;
  for (int i = 0; i < kStacks; ++i) {
    for (int j = 0; j < kSlices; ++j) {
      const uint32_t p = first + i * kSlices + j, q = first + i * kSlices + (j + 1) % kSlices;
      idx.insert(idx.end(), {p, p + kSlices, q, q, p + kSlices, q + kSlices});
    }
  }
}

}  // namespace

ArmJoints ArmJointsOf(const ArmPlacement& arm, const HandShape& shape) {
  ArmJoints j;
  j.wrist = arm.rig_from_hand.translation();
  j.elbow = arm.rig_from_hand * Eigen::Vector3d(0, -HandModel::kForearmLength * shape.scale, 0);
  j.elbow_vector = arm.upper_arm_direction.normalized();
  j.shoulder = j.elbow + arm.upper_arm_length * shape.scale * j.elbow_vector;
  j.wrist_vector = (j.elbow - j.wrist).normalized();
  return j;
}

void PlaceArm(const ArmPlacement& arm, const HandShape& shape, PosedMesh* mesh) {
  for (Eigen::Vector3f& p : mesh->positions)
    p = (arm.rig_from_hand * p.cast<double>()).cast<float>();
  const Eigen::Matrix3d r = arm.rig_from_hand.linear();
  for (Eigen::Vector3f& n : mesh->normals) n = (r * n.cast<double>()).cast<float>();
  const ArmJoints j = ArmJointsOf(arm, shape);
  const double s = shape.scale;
  const Eigen::Vector3d end = j.shoulder + kPastShoulder * s * j.elbow_vector;
  AddTube(j.elbow, end, kElbowRadius * s, kShoulderRadius * s, mesh);
  AddBall(j.elbow, kElbowRadius * s, mesh);
}

Eigen::Quaterniond ForearmSwing(const Eigen::Vector3d& forearm) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, -1, 0), forearm.normalized());
}

}  // namespace handpose
