// handdb testset --out DIR [--seed S] [--frames N] [--sets ...] [--subjects ...] [--conditions ...]
#include <cstdio>

#include "commands.h"
#include "handpose/builder/test_set.h"
#include "handpose/core/default_paths.h"

namespace handpose::cli {

Action AddTestSetCommand(CLI::App& app) {
  auto o = std::make_shared<TestSetOptions>();
  o->mesh_path = DefaultMeshPath();
  o->rig_path = DefaultRigPath();
  CLI::App* cmd = app.add_subcommand(
      "testset", "render a two-camera test set over pose sources, subjects and conditions");
  cmd->add_option("--out", o->out_dir, "output folder")->required();
  cmd->add_option("--seed", o->seed, "1 is the tuning set, 2 the test set by convention")
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "frame pairs with the hand per clip")
      ->capture_default_str();
  cmd->add_option("--background-frames", o->background_frames)->capture_default_str();
  cmd->add_option("--sets", o->sets,
                  "synergy (natural motion out of the database's prior), natural (the prior's), "
                  "uniform, handfree (no hand: false hands)")
      ->delimiter(',');
  cmd->add_option("--subjects", o->subjects, "base (light skin), large (dark), small (medium)")
      ->delimiter(',');
  cmd->add_option("--conditions", o->conditions,
                  "nominal, placed, noisy, clutter, photo, shadow, webcam, sleeve")
      ->delimiter(',');
  cmd->add_option("--mesh", o->mesh_path)->capture_default_str();
  cmd->add_option("--rig", o->rig_path)->capture_default_str();
  return [o]() {
    const int frames = WriteTestSet(*o);
    std::printf("wrote %s/testset.json: %d frame pairs with a hand\n", o->out_dir.c_str(), frames);
    return 0;
  };
}

}  // namespace handpose::cli
