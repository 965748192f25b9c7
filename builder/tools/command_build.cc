// handdb build --grid G --out DB.h5 [--mesh M] [--rig R] [--threads N] [--shard I/N] [--resume]
#include <csignal>
#include <cstdio>

#include "commands.h"
#include "handpose/builder/database_builder.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"

namespace handpose::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct BuildArgs {
  BuildOptions options;
  std::string shard;
  std::string hand = "right";
  bool quiet = false;
};

}  // namespace

Action AddBuildCommand(CLI::App& app) {
  auto args = std::make_shared<BuildArgs>();
  args->options.mesh_path = DefaultMeshPath();
  args->options.rig_path = DefaultRigPath();
  CLI::App* cmd = app.add_subcommand("build", "render a grid of poses into a pose database");
  cmd->add_option("--grid", args->options.grid_path, "grid specification (YAML)")->required();
  cmd->add_option("--out", args->options.out_path, "database to write (HDF5)")->required();
  cmd->add_option("--mesh", args->options.mesh_path, "rigged hand mesh")->capture_default_str();
  cmd->add_option("--rig", args->options.rig_path, "camera rig")->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "build only shard I of N, as I/N (see handdb merge)");
  cmd->add_flag("--resume", args->options.resume, "continue an interrupted build from its journal");
  cmd->add_option("--hand", args->hand, "right or left")->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--scale", args->options.shape.scale, "hand size factor")->capture_default_str();
  cmd->add_option("--finger-length", args->options.shape.finger_length)->capture_default_str();
  cmd->add_option("--finger-thickness", args->options.shape.finger_thickness)
      ->capture_default_str();
  cmd->add_option("--palm-breadth", args->options.shape.palm_breadth)->capture_default_str();
  cmd->add_option("--block", args->options.block_size, "entries per journal block")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  AddMaxPosesOption(cmd, &args->options.max_poses);
  return [args]() {
    BuildOptions options = args->options;
    options.hand = args->hand == "left" ? Handedness::kLeft : Handedness::kRight;
    options.progress = !args->quiet;
    if (!args->shard.empty()) {
      int i = -1, n = -1;
      char tail = 0;
      if (std::sscanf(args->shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2) {
        throw InputError("--shard", "'" + args->shard + "' is not I/N");
      }
      options.shard_index = i;
      options.shard_count = n;
    }
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const BuildResult r = BuildDatabase(options, &g_stop);
    if (r.damaged_from >= 0) {
      std::fprintf(stderr,
                   "handdb: %s.journal was damaged from entry %lld on; those entries were "
                   "rendered again\n",
                   options.out_path.c_str(), static_cast<long long>(r.damaged_from));
    }
    if (r.interrupted) {
      std::fprintf(stderr,
                   "handdb: interrupted; %s.journal keeps the finished blocks: run the same "
                   "command with --resume to continue\n",
                   options.out_path.c_str());
      return kExitInterrupted;
    }
    const uint64_t built = r.entries - r.resumed_from;
    std::printf(
        "wrote %s: %llu entries (%llu rendered in %.1f s, %.0f entries/s; %llu resumed), "
        "%llu views without a usable hand\n",
        options.out_path.c_str(), static_cast<unsigned long long>(r.entries),
        static_cast<unsigned long long>(built), r.seconds, r.seconds > 0 ? built / r.seconds : 0.0,
        static_cast<unsigned long long>(r.resumed_from),
        static_cast<unsigned long long>(r.failed_views));
    return kExitOk;
  };
}

}  // namespace handpose::cli
