// The handmatch subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include "handpose/core/cli_main.h"

namespace handpose::cli {
Action AddRunCommand(CLI::App& app);
Action AddEvalFileCommand(CLI::App& app);
Action AddEvalCommand(CLI::App& app);

}  // namespace handpose::cli
