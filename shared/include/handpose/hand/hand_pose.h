// The 21 degrees of freedom of the hand model: 18 of the fingers and 3 of the
// wrist and forearm, as in the paper. docs/hand-model.md is the table in prose;
// DofTable() is the same table in code and the one source of truth.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace handpose {

enum class Dof : int {
  kThumbCmFlexion,
  kThumbCmAbduction,
  kThumbOpposition,
  kThumbMcpFlexion,
  kThumbIpFlexion,
  kIndexMcpFlexion,
  kIndexPipFlexion,
  kIndexSpread,
  kMiddleMcpFlexion,
  kMiddlePipFlexion,
  kMiddleSpread,
  kRingMcpFlexion,
  kRingPipFlexion,
  kRingSpread,
  kLittleMcpFlexion,
  kLittlePipFlexion,
  kLittleSpread,
  kPalmArch,
  kWristFlexion,
  kWristDeviation,
  kForearmRotation,
};

inline constexpr int kNumDofs = 21;
inline constexpr int kNumFingerDofs = 18;

struct DofInfo {
  const char* name;   // snake_case, used in files, flags and output
  const char* joint;  // the mesh joint it rotates
  const char* axis;   // rotation axis, in words
  double min_deg;     // anatomical range; 0 is the mesh's rest pose
  double max_deg;
  const char* positive;  // what a positive angle does
};

const std::array<DofInfo, kNumDofs>& DofTable();

// Index of a DOF by name, or -1 when there is none of that name.
int DofIndex(std::string_view name);

// A hand pose: the 21 angles in degrees, in DofTable() order.
struct HandPose {
  std::array<double, kNumDofs> deg{};

  double& operator[](Dof d) { return deg[static_cast<int>(d)]; }
  double operator[](Dof d) const { return deg[static_cast<int>(d)]; }

  // Limits every angle to its anatomical range.
  HandPose Clamped() const;

  // Parses "name=deg,name=deg,..." over the rest pose; unnamed DOFs stay 0.
  // Throws InputError naming `source` on an unknown name, a bad number or an
  // angle outside the DOF's range.
  static HandPose Parse(std::string_view text, const std::string& source = "pose");
  std::string ToString() const;  // the non-zero angles in Parse() syntax
};

}  // namespace handpose
