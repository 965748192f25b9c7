// The handdb subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include <cstdint>

#include "handpose/builder/pose_grid.h"
#include "handpose/core/cli_main.h"

namespace handpose::cli {

// --max-poses: the grid size above which a grid is refused (1 .. 2^32 - 1).
inline void AddMaxPosesOption(CLI::App* cmd, uint64_t* max_poses) {
  cmd->add_option("--max-poses", *max_poses, "refuse grids of more poses than this")
      ->check(CLI::Range(uint64_t{1}, uint64_t{(1ull << 32) - 1}))
      ->capture_default_str();
}

Action AddFeaturesCommand(CLI::App& app);
Action AddRenderCommand(CLI::App& app);
Action AddBoardViewsCommand(CLI::App& app);
Action AddGridCommand(CLI::App& app);
Action AddBuildCommand(CLI::App& app);
Action AddMergeCommand(CLI::App& app);
Action AddInspectCommand(CLI::App& app);
Action AddDiffCommand(CLI::App& app);
Action AddVerifyCommand(CLI::App& app);
Action AddClipCommand(CLI::App& app);
Action AddTestSetCommand(CLI::App& app);
Action AddRgbdClipCommand(CLI::App& app);

}  // namespace handpose::cli
