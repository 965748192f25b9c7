// A prior over natural hand poses, for database patterns and test material:
// fingers that move together as real hands do. Entry i of a sample with seed s is
// a function of (s, i) alone (a counter-based generator), so samples are the
// same whatever the order or thread they are drawn in, on any platform.
//
// The model (all angles clamped to DofTable() ranges):
//  - a hand closure c, uniform in [0, 1];
//  - per finger a deviation that is correlated along the hand (index -> middle ->
//    ring -> little, correlation 0.6, 0.7 and 0.8: ring and little move together
//    most), and with probability 0.3 one finger leaves the others (pointing,
//    a "V", a raised little finger);
//  - MCP and PIP follow the finger's closure with small independent jitter,
//    and, when asked (`decoupling`), apart from each other: a hand hooks its
//    fingers (MCP straight, PIP bent) or lays them flat (the reverse); the
//    DIP follows the PIP (the hand model couples it);
//  - spread shrinks as the hand closes;
//  - the palm arches with ring and little finger closure;
//  - the thumb moves along its usual path from extended to opposed (CM flexion,
//    abduction and opposition with MCP and IP together), following the index
//    closure with probability 0.4 (pinching), independently otherwise; with
//    `decoupling`, its abduction leaves the path by a normal 100 x decoupling
//    degrees;
//  - the wrist flexes and deviates about its neutral position (normal, sd 25
//    and 10 degrees) and the forearm rotates uniformly over its range.
#pragma once

#include <cstdint>

#include "handpose/hand/hand_pose.h"

namespace handpose {

// `decoupling` > 0 moves each finger's MCP and PIP apart by a normal share of
// its closure with this sd, and the thumb's abduction off its path (0: they
// follow the closure and the path together).
HandPose SampleNaturalPose(uint64_t seed, uint64_t index, double decoupling = 0);

// A uniform pose: every DOF independent and uniform over its range (a stress prior).
HandPose SampleUniformPose(uint64_t seed, uint64_t index);

}  // namespace handpose
