// Two-camera test material as the matcher receives it from real cameras: shaded
// colour frames of the hand in motion composited over a background, written as
// two videos, with hand-free background frames first, and the ground truth (the
// 21 angles and 25 joint positions of every frame).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "handpose/hand/hand_model.h"

namespace handpose {

enum class Motion {
  kNatural,  // natural poses (the database's prior), with scripted gestures mixed in
  kSynergy,  // natural motion from a second, independent model (synergy_motion.h)
  kUniform,  // every DOF independent and uniform in its range (a stress set)
};
const char* MotionName(Motion m);             // "natural", "synergy", "uniform"
Motion MotionNamed(const std::string& name);  // InputError for another name

enum class Backdrop {
  kSmooth,   // a colour gradient with soft blobs
  kClutter,  // a cluttered room: overlapping textured shapes, half in skin-like hues
  kPhoto,    // a random crop of a picture from photos_dir
};
enum class SkinTone { kLight, kMedium, kDark };
const char* BackdropName(Backdrop b);
const char* SkinToneName(SkinTone t);

// How the recording differs from the database's nominal conditions. Each is
// drawn per camera from the clip seed where it varies.
struct ClipConditions {
  // Each camera moved round the hand (degrees of azimuth and elevation, drawn
  // within +/- this), its distance scaled (within 1 +/- this) and the image
  // rolled (within +/- this degrees).
  double orbit_deg = 0;
  double distance_spread = 0;
  double roll_deg = 0;
  double noise_sigma = 0;  // read noise on every frame, grey levels (sd)
  double shot_noise = 0;   // shot noise: variance grows by this per grey level
  // The lighting of the hand frames against the background frames': a gain and
  // a white balance (B, G, R multipliers, a colour temperature change).
  double brightness = 1.0;
  std::array<double, 3> white_balance{1, 1, 1};
  // Auto exposure and white balance drifting over the clip: the gain falls by
  // this fraction by the end, blue and red move by half of it, apart.
  double drift = 0;
  Backdrop backdrop = Backdrop::kSmooth;
  bool clutter = false;  // a few flat shapes and lines on the backdrop
  std::string photos_dir = "/usr/share/backgrounds/gnome";  // for Backdrop::kPhoto
  bool shadow = false;       // the hand and forearm cast a soft shadow on the background
  int jpeg_quality = 0;      // > 0: every frame through JPEG at this quality (a webcam)
  bool motion_blur = false;  // each frame the mean of three instants within it
  bool sleeve = false;       // a cloth sleeve over the forearm, ending at a random point
  SkinTone skin = SkinTone::kLight;
  bool moving_object = false;  // an object crosses the scene after the background frames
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
  // The whole arm moves (arm_motion.h): the hand swung and moved in the rig
  // frame, with the upper arm; the ground truth gains the arm's joints and the
  // hand's placement. For a rig that sees the arm (models/rigs/arm.yaml).
  bool arm = false;
  void Check() const;  // throws InputError
};

// The conditions as recorded in clip.json and testset.json.
nlohmann::ordered_json ConditionsJson(const ClipConditions& c);

// Writes cam0.avi, cam1.avi (MJPG), background0.png, background1.png,
// ground_truth.jsonl, clip.json (options, conditions, the rig as recorded),
// rig.yaml (the same rig, as a calibration for handmatch run --cameras) and
// the true hand-and-forearm masks of every frame after the background frames,
// masks/cam0/NNNNNN.png and masks/cam1/NNNNNN.png (frame numbers as in the
// videos; all black when the hand is away), into out_dir (which must exist).
void WriteTestClip(const ClipOptions& options);

}  // namespace handpose
