// RGB-D test material for the second front end (Gil et al. 2014): a Kinect v1
// looking at the operator's hand in a room with furniture and a person behind,
// colour and registered depth per frame in the on-disk form of rgbd_sequence.h,
// with the ground truth of every frame: the five fingertips and the palm
// centre in 3D (sensor frame, metres) and in the image.
#pragma once

#include <cstdint>
#include <string>

#include "handpose/builder/test_clip.h"
#include "handpose/hand/hand_model.h"
#include "handpose/rgbd/rgbd_sequence.h"

namespace handpose {

// The paper's motion families (section 5: S1-S4 and S5-S8): the wrist turning
// about each axis while the hand moves, and the fingers flexing and extending.
enum class RgbdMotion { kYaw, kPitch, kRoll, kFlex };
const char* RgbdMotionName(RgbdMotion m);             // "yaw", "pitch", "roll", "flex"
RgbdMotion RgbdMotionNamed(const std::string& name);  // InputError for another name

// The paper's two lightings: artificial light alone (warm), and artificial
// with daylight through a window (cooler, brighter, falling off across the room).
enum class RgbdLighting { kArtificial, kMixed };
const char* RgbdLightingName(RgbdLighting l);  // "artificial", "mixed"
RgbdLighting RgbdLightingNamed(const std::string& name);

struct RgbdClipOptions {
  std::string out_dir;  // created when missing
  std::string mesh_path;
  HandShape shape;
  Handedness hand = Handedness::kRight;
  RgbdMotion motion = RgbdMotion::kFlex;
  RgbdLighting lighting = RgbdLighting::kArtificial;
  SkinTone skin = SkinTone::kLight;
  bool sleeve = true;        // a sleeve from the wrist on (the paper's 7-vertex hand)
  bool person = true;        // someone standing behind (the paper's experiments)
  bool objects = true;       // a table, boxes and balls, some in skin-like hues
  bool second_hand = false;  // the operator's other hand beside the first, open
  int frames = 200;          // the paper's sequences are 200 frames
  uint64_t seed = 1;
  RgbdIntrinsics intrinsics;  // 640 x 480 at 30 fps, a Kinect's colour camera
  void Check() const;         // throws InputError
};

// Writes the sequence (rgbd.json, associations.txt, rgb/, depth/),
// ground_truth.jsonl and clip.json (the options) into out_dir. Prints progress
// lines to stderr when `progress`.
void WriteRgbdClip(const RgbdClipOptions& options, bool progress);

}  // namespace handpose
