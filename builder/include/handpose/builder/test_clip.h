// Two-camera test material as the matcher receives it from real cameras: shaded
// colour frames of the hand in motion composited over a background, written as
// two videos, with hand-free background frames first, and the ground truth (the
// 21 angles and 25 joint positions of every frame).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handpose/hand/hand_model.h"

namespace handpose {

enum class Motion {
  kNatural,  // natural poses (the prior), with scripted gestures mixed in
  kUniform,  // every DOF independent and uniform in its range (a stress set)
};

// How the recording differs from the database's nominal conditions.
struct ClipConditions {
  // Each camera moved round the hand (degrees of azimuth and elevation, drawn
  // within +/- this), its distance scaled (within 1 +/- this) and the image
  // rolled (within +/- this degrees). All drawn per camera from the clip seed.
  double orbit_deg = 0;
  double distance_spread = 0;
  double roll_deg = 0;
  double noise_sigma = 0;   // Gaussian sensor noise on every frame, grey levels
  double brightness = 1.0;  // hand frames' brightness relative to the background frames
  bool clutter = false;     // objects on the background
};

struct ClipOptions {
  std::string out_dir;
  std::string mesh_path;
  std::string rig_path;
  HandShape shape;
  Handedness hand = Handedness::kRight;
  Motion motion = Motion::kNatural;
  ClipConditions conditions;
  uint64_t seed = 1;
  int frames = 120;            // frame pairs with the hand
  int background_frames = 10;  // hand-free frame pairs before them
  int frames_per_pose = 20;    // the motion passes a new pose this often
  double fps = 30;
  // Non-empty: the key poses are these gestures in order (open, grasp, pinch,
  // point, two, three, four, letter_y, letter_l; "away": the hand out of view),
  // each held for frames_per_pose, instead of the motion above.
  std::vector<std::string> script;
  void Check() const;  // throws InputError
};

// Writes cam0.avi, cam1.avi (MJPG), background0.png, background1.png,
// ground_truth.jsonl and clip.json (options, conditions, the rig as recorded)
// into out_dir (which must exist).
void WriteTestClip(const ClipOptions& options);

}  // namespace handpose
