// The handdb subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include "handpose/core/cli_main.h"

namespace handpose::cli {
Action AddFeaturesCommand(CLI::App& app);
Action AddRenderCommand(CLI::App& app);
Action AddGridCommand(CLI::App& app);
Action AddBuildCommand(CLI::App& app);
Action AddMergeCommand(CLI::App& app);
Action AddInspectCommand(CLI::App& app);
Action AddDiffCommand(CLI::App& app);
Action AddVerifyCommand(CLI::App& app);
Action AddClipCommand(CLI::App& app);
Action AddTestSetCommand(CLI::App& app);

}  // namespace handpose::cli
