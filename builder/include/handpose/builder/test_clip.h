// Two-camera test material as the matcher receives it from real cameras: shaded
// colour frames of the hand in motion composited over a background, written as
// two videos, with hand-free background frames first, and the ground truth (the
// 21 angles and 25 joint positions of every frame).
#pragma once

#include <cstdint>
#include <string>

#include "handpose/hand/hand_model.h"

namespace handpose {

struct ClipOptions {
  std::string out_dir;
  std::string mesh_path;
  std::string rig_path;
  HandShape shape;
  Handedness hand = Handedness::kRight;
  uint64_t seed = 1;
  int frames = 120;            // frame pairs with the hand
  int background_frames = 10;  // hand-free frame pairs before them
  int frames_per_pose = 20;    // the motion passes a new natural pose this often
  double fps = 30;
  void Check() const;  // throws InputError
};

// Writes cam0.avi, cam1.avi (MJPG), background0.png, background1.png,
// ground_truth.jsonl and clip.json into out_dir (which must exist).
void WriteTestClip(const ClipOptions& options);

}  // namespace handpose
