// The five fingers, and what each is made of in the model: the DOFs that flex
// it and the mesh joints at its base and tip. The one place that knows which
// angle belongs to which finger (the robot mapping, the safety guard's reports
// and the evaluation use it).
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "handpose/hand/hand_pose.h"

namespace handpose {

enum class Finger { kThumb = 0, kIndex, kMiddle, kRing, kLittle };
inline constexpr int kNumFingers = 5;

const char* FingerName(Finger f);  // "thumb", "index", "middle", "ring", "little"
std::optional<Finger> FingerByName(std::string_view name);

// The DOFs whose flexion closes the finger: MCP and PIP (the DIP follows the
// PIP), for the thumb CM, MCP and IP flexion.
std::span<const Dof> FlexionDofs(Finger f);
// A long finger's (index to little) sideways DOF.
Dof SpreadDof(Finger f);
// Their sum, degrees.
double Flexion(const HandPose& pose, Finger f);

// Mesh joints (MeshJointNames order) at the finger's base and tip. The thumb's
// base is its metacarpal's, since opposition moves the whole metacarpal.
int BaseJoint(Finger f);
int TipJoint(Finger f);

}  // namespace handpose
