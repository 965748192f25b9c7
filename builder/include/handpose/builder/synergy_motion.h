// A second model of natural hand motion, written apart from the database's
// prior (natural_pose_prior.h) so that the evaluation can test poses from
// outside the distribution the database was drawn from. It differs on purpose
// in every part:
//  - key poses from postural synergies (after Santello, Flanders & Soechting
//    1998: a few whole-hand patterns carry most of the variance of grasping
//    postures) about a relaxed rest posture, not a uniform closure: S1 closes
//    the hand, more on the little-finger side, with the thumb; S2 trades MCP
//    for PIP flexion (a flat hand against a hook); S3 closes one side of the
//    hand against the other (precision grips), with thumb opposition;
//  - every fourth key pose a letter of the American fingerspelling alphabet
//    (A, B, C, D, E, F, I, O, S, U, V, W, X, Y), not the clip's gestures;
//  - the wrist uniform over a flexion band, the forearm's rotation normal
//    about neutral (the prior has them normal and uniform);
//  - in the transitions each finger, the thumb and the wrist move with their
//    own delay and a minimum-jerk profile, not all together.
// Entry (seed, k) is a function of those alone, on any platform.
#pragma once

#include <cstdint>

#include "handpose/hand/hand_pose.h"

namespace handpose {

// The k-th key pose of a synergy-model sequence.
HandPose SynergyKeyPose(uint64_t seed, int k);

// The pose at t in [0, 1] of the way from key pose k (a) to key pose k + 1 (b):
// each effector (a finger, the thumb, the palm's arch, the wrist and forearm)
// starts after its own delay, drawn from (seed, k), and takes 60% of the way.
HandPose SynergyTransition(const HandPose& a, const HandPose& b, double t, uint64_t seed, int k);

}  // namespace handpose
