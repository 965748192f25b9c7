// Arm motion for test clips (handdb clip --arm): the whole arm moving as an
// operator's does in front of the cameras, for the arm pose of paper section
// 3.4. Key placements drawn from the seed, eased between: the forearm swung up
// to 20 degrees either way from upright, the wrist moved a few centimetres, the
// upper arm leaving the elbow 15-60 degrees from the forearm's line, downwards,
// backwards and to the operator's side (the hand raised, as in the paper's
// experiments).
#pragma once

#include <cstdint>

#include "handpose/hand/arm.h"

namespace handpose {

// The arm at `key_position` key placements into the motion (2.5: half-way
// between the third and the fourth), deterministic in the seed.
ArmPlacement ArmMotionAt(uint64_t seed, Handedness hand, double key_position);

}  // namespace handpose
