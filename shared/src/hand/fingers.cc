#include "handpose/hand/fingers.h"

#include "handpose/core/error.h"

namespace handpose {

const char* FingerName(Finger f) {
  static const char* kNames[kNumFingers] = {"thumb", "index", "middle", "ring", "little"};
  return kNames[static_cast<int>(f)];
}

std::optional<Finger> FingerByName(std::string_view name) {
  for (int f = 0; f < kNumFingers; ++f) {
    if (name == FingerName(static_cast<Finger>(f))) return static_cast<Finger>(f);
  }
  return std::nullopt;
}

std::span<const Dof> FlexionDofs(Finger f) {
  static constexpr Dof kThumb[] = {Dof::kThumbCmFlexion, Dof::kThumbMcpFlexion,
                                   Dof::kThumbIpFlexion};
  static constexpr Dof kFingers[4][2] = {{Dof::kIndexMcpFlexion, Dof::kIndexPipFlexion},
                                         {Dof::kMiddleMcpFlexion, Dof::kMiddlePipFlexion},
                                         {Dof::kRingMcpFlexion, Dof::kRingPipFlexion},
                                         {Dof::kLittleMcpFlexion, Dof::kLittlePipFlexion}};
  if (f == Finger::kThumb) return kThumb;
  return kFingers[static_cast<int>(f) - 1];
}

Dof SpreadDof(Finger f) {
  static constexpr Dof kSpread[4] = {Dof::kIndexSpread, Dof::kMiddleSpread, Dof::kRingSpread,
                                     Dof::kLittleSpread};
  HANDPOSE_CHECK(f != Finger::kThumb);
  return kSpread[static_cast<int>(f) - 1];
}

double Flexion(const HandPose& pose, Finger f) {
  double sum = 0;
  for (const Dof d : FlexionDofs(f)) sum += pose[d];
  return sum;
}

int BaseJoint(Finger f) {
  constexpr int kBase[kNumFingers] = {1, 6, 11, 16, 21};
  return kBase[static_cast<int>(f)];
}

int TipJoint(Finger f) {
  constexpr int kTip[kNumFingers] = {4, 9, 14, 19, 24};
  return kTip[static_cast<int>(f)];
}

}  // namespace handpose
