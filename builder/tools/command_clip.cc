// handdb clip --out DIR [--frames N] [--seed S]: a rendered two-camera test clip.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "handpose/builder/test_clip.h"
#include "handpose/core/default_paths.h"

namespace handpose::cli {

Action AddClipCommand(CLI::App& app) {
  auto o = std::make_shared<ClipOptions>();
  o->mesh_path = DefaultMeshPath();
  o->rig_path = DefaultRigPath();
  auto hand = std::make_shared<std::string>("right");
  CLI::App* cmd = app.add_subcommand(
      "clip", "render a two-camera clip of natural hand motion with its ground truth");
  cmd->add_option("--out", o->out_dir, "output folder (created)")->required();
  cmd->add_option("--frames", o->frames, "frame pairs with the hand")->capture_default_str();
  cmd->add_option("--background-frames", o->background_frames, "hand-free frame pairs first")
      ->capture_default_str();
  cmd->add_option("--frames-per-pose", o->frames_per_pose, "frames between natural poses")
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frame rate")->capture_default_str();
  cmd->add_option("--seed", o->seed, "which poses")->capture_default_str();
  cmd->add_option("--mesh", o->mesh_path, "rigged hand mesh")->capture_default_str();
  cmd->add_option("--rig", o->rig_path, "camera rig")->capture_default_str();
  cmd->add_option("--hand", *hand, "right or left")->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--scale", o->shape.scale, "hand size factor")->capture_default_str();
  cmd->add_option("--finger-thickness", o->shape.finger_thickness)->capture_default_str();
  cmd->add_option("--palm-breadth", o->shape.palm_breadth)->capture_default_str();
  auto motion = std::make_shared<std::string>("natural");
  cmd->add_option("--motion", *motion,
                  "natural: the database's prior with gestures; synergy: a second, independent "
                  "natural-motion model (out of the database's prior); uniform: independent "
                  "uniform joints")
      ->check(CLI::IsMember({"natural", "synergy", "uniform"}))
      ->capture_default_str();
  cmd->add_option("--script", o->script,
                  "gestures in order instead (open,grasp,pinch,point,two,three,four,letter_y,"
                  "letter_l; away = no hand; camera failures while the hand holds still: cap0, "
                  "cap1 = a lens cap, glare0, glare1 = a white frame, noise0, noise1, dim, bright "
                  "= the scene's lighting x0.5, x1.7), each held for --frames-per-pose")
      ->delimiter(',');
  cmd->add_flag("--arm", o->arm,
                "the whole arm moves: forearm swung and moved, the upper arm in view; the truth "
                "gains the wrist, elbow and shoulder (use a rig that sees the arm: "
                "models/rigs/arm.yaml)");
  ClipConditions& c = o->conditions;
  cmd->add_option("--orbit", c.orbit_deg, "move each camera up to this many degrees round the hand")
      ->capture_default_str();
  cmd->add_option("--distance-spread", c.distance_spread, "camera distance within 1 +/- this")
      ->capture_default_str();
  cmd->add_option("--roll", c.roll_deg, "image roll up to this many degrees")
      ->capture_default_str();
  cmd->add_option("--noise", c.noise_sigma, "sensor noise, grey levels (sd)")
      ->capture_default_str();
  cmd->add_option("--brightness", c.brightness, "hand frames' brightness against the background's")
      ->capture_default_str();
  cmd->add_flag("--clutter", c.clutter, "a few flat shapes on the background");
  auto backdrop = std::make_shared<std::string>("smooth");
  cmd->add_option("--backdrop", *backdrop,
                  "smooth; clutter (a cluttered room, skin-like hues and texture behind the "
                  "hand); photo (a crop of a picture from --photos)")
      ->check(CLI::IsMember({"smooth", "clutter", "photo"}))
      ->capture_default_str();
  cmd->add_option("--photos", c.photos_dir, "pictures for --backdrop photo")->capture_default_str();
  cmd->add_flag("--shadow", c.shadow, "the hand casts a soft shadow on the background");
  cmd->add_option("--white-balance", c.white_balance,
                  "the hand frames' B,G,R gains against the background's (a colour change)")
      ->delimiter(',');
  cmd->add_option("--drift", c.drift,
                  "auto exposure and white balance drift: the gain falls by this fraction over "
                  "the clip")
      ->capture_default_str();
  cmd->add_option("--shot-noise", c.shot_noise, "shot noise, variance per grey level")
      ->capture_default_str();
  cmd->add_option("--jpeg", c.jpeg_quality, "JPEG quality of every frame (a webcam; 0: none)")
      ->capture_default_str();
  cmd->add_flag("--motion-blur", c.motion_blur, "each frame the mean of three instants");
  cmd->add_flag("--sleeve", c.sleeve, "a cloth sleeve over the forearm");
  auto skin = std::make_shared<std::string>("light");
  cmd->add_option("--skin", *skin, "skin tone")
      ->check(CLI::IsMember({"light", "medium", "dark"}))
      ->capture_default_str();
  cmd->add_flag("--moving-object", c.moving_object, "an object crosses the scene");
  return [o, hand, motion, backdrop, skin]() {
    ClipOptions options = *o;
    options.motion = MotionNamed(*motion);
    options.hand = *hand == "left" ? Handedness::kLeft : Handedness::kRight;
    options.conditions.backdrop = *backdrop == "clutter" ? Backdrop::kClutter
                                  : *backdrop == "photo" ? Backdrop::kPhoto
                                                         : Backdrop::kSmooth;
    options.conditions.skin = *skin == "dark"     ? SkinTone::kDark
                              : *skin == "medium" ? SkinTone::kMedium
                                                  : SkinTone::kLight;
    std::error_code ec;
    std::filesystem::create_directories(options.out_dir, ec);
    WriteTestClip(options);
    std::printf("wrote %s: cam0.avi, cam1.avi (%d + %d frames), ground_truth.jsonl\n",
                options.out_dir.c_str(), options.background_frames, options.frames);
    return 0;
  };
}

}  // namespace handpose::cli
