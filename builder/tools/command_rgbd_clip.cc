// handdb rgbd-clip --out DIR [--frames N] [--seed S] [--motion M] [--lighting L]
// [--skin T]: a rendered RGB-D (Kinect v1) clip with fingertip and palm truth.
#include <cstdio>

#include "commands.h"
#include "handpose/builder/rgbd_clip.h"
#include "handpose/core/default_paths.h"

namespace handpose::cli {

Action AddRgbdClipCommand(CLI::App& app) {
  auto o = std::make_shared<RgbdClipOptions>();
  o->mesh_path = DefaultMeshPath();
  auto motion = std::make_shared<std::string>("flex");
  auto lighting = std::make_shared<std::string>("artificial");
  auto skin = std::make_shared<std::string>("light");
  auto hand = std::make_shared<std::string>("right");
  auto bare_forearm = std::make_shared<bool>(false);
  auto no_person = std::make_shared<bool>(false);
  auto no_objects = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "rgbd-clip", "render an RGB-D (Kinect v1) clip of the hand with fingertip and palm truth");
  cmd->add_option("--out", o->out_dir, "output folder (created)")->required();
  cmd->add_option("--frames", o->frames, "frames")->capture_default_str();
  cmd->add_option("--seed", o->seed, "the room, the start point, the noise")->capture_default_str();
  cmd->add_option("--motion", *motion,
                  "yaw, pitch, roll (the wrist turning while the hand moves) or flex (the "
                  "fingers flexing and extending): the paper's motion families")
      ->check(CLI::IsMember({"yaw", "pitch", "roll", "flex"}))
      ->capture_default_str();
  cmd->add_option("--lighting", *lighting, "artificial, or mixed (artificial and daylight)")
      ->check(CLI::IsMember({"artificial", "mixed"}))
      ->capture_default_str();
  cmd->add_option("--skin", *skin, "skin tone")
      ->check(CLI::IsMember({"light", "medium", "dark"}))
      ->capture_default_str();
  cmd->add_option("--hand", *hand, "right or left")->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--scale", o->shape.scale, "hand size factor")->capture_default_str();
  cmd->add_option("--mesh", o->mesh_path, "rigged hand mesh")->capture_default_str();
  cmd->add_flag("--bare-forearm", *bare_forearm, "no sleeve: skin up to the elbow");
  cmd->add_flag("--no-person", *no_person, "nobody behind the hand");
  cmd->add_flag("--no-objects", *no_objects, "no furniture or objects");
  cmd->add_flag("--two-hands", o->second_hand, "the other hand beside the first, open");
  return [o, motion, lighting, skin, hand, bare_forearm, no_person, no_objects]() {
    RgbdClipOptions options = *o;
    options.motion = RgbdMotionNamed(*motion);
    options.lighting = RgbdLightingNamed(*lighting);
    options.skin = *skin == "dark"     ? SkinTone::kDark
                   : *skin == "medium" ? SkinTone::kMedium
                                       : SkinTone::kLight;
    options.hand = ParseHandedness(*hand, "--hand");
    options.sleeve = !*bare_forearm;
    options.person = !*no_person;
    options.objects = !*no_objects;
    WriteRgbdClip(options, true);
    std::printf("wrote %s: %d RGB-D frames (rgb/, depth/, associations.txt), ground_truth.jsonl\n",
                options.out_dir.c_str(), options.frames);
    return 0;
  };
}

}  // namespace handpose::cli
