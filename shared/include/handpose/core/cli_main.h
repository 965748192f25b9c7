// The main of every handpose tool (handdb, handmatch): one subcommand a call, and
// the error tiers' last step — an InputError becomes one line on stderr, exit 2.
// Header-only, so that the shared library does not depend on CLI11; the tools do.
#pragma once

#include <opencv2/core/utils/logger.hpp>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <map>

#include "handpose/core/error.h"

namespace handpose::cli {

// A registered subcommand's action; it returns the process exit code.
using Action = std::function<int()>;
using AddCommand = Action (*)(CLI::App&);

inline int RunTool(const char* name, const char* description,
                   std::initializer_list<AddCommand> commands, int argc, char** argv) {
  CLI::App app{description};
  app.require_subcommand(1);
  // Errors are reported once, as one line naming the file; OpenCV's own log would repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::map<CLI::App*, Action> actions;
  for (AddCommand add : commands) {
    const size_t before = app.get_subcommands({}).size();
    Action action = add(app);
    actions[app.get_subcommands({})[before]] = std::move(action);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [command, action] : actions) {
      if (command->parsed()) return action();
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
  return 2;
}

}  // namespace handpose::cli
