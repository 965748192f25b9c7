// The handmatch subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace handpose::cli {

using Action = std::function<int()>;  // returns the exit code

Action AddRunCommand(CLI::App& app);
Action AddEvalFileCommand(CLI::App& app);
Action AddEvalCommand(CLI::App& app);

}  // namespace handpose::cli
