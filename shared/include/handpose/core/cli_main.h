// The main of every handpose tool (handdb, handmatch, handrobot-sim, the
// benchmarks): one subcommand a call, and the error tiers' last step — every
// error becomes one line on stderr and the exit code of docs/exit-codes.md.
// Header-only, so that the shared library does not depend on CLI11; the tools do.
#pragma once

#include <opencv2/core/utils/logger.hpp>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <map>
#include <new>
#include <optional>

#include "handpose/core/error.h"
#include "handpose/core/log.h"
#include "handpose/version.h"

namespace handpose::cli {

// A registered subcommand's action; it returns the process exit code.
using Action = std::function<int()>;
using AddCommand = Action (*)(CLI::App&);

// One line on stderr, "<name>: <what>"; returns `code`.
inline int ReportFailure(const char* name, const std::string& what, int code) {
  std::fprintf(stderr, "%s: %s\n", name, what.c_str());
  return code;
}

// Runs `action`; an error it throws becomes one line and its tier's exit code
// (also for programs without subcommands: the ROS nodes).
inline int RunReportingErrors(const char* name, const Action& action) {
  try {
    return action();
  } catch (const InputError& e) {
    return ReportFailure(name, e.what(), kExitBadInput);
  } catch (const EnvironmentError& e) {
    return ReportFailure(name, e.what(), kExitEnvironment);
  } catch (const std::bad_alloc&) {
    return ReportFailure(name, "out of memory", kExitEnvironment);
  } catch (const std::exception& e) {
    return ReportFailure(name, std::string("internal error: ") + e.what(), kExitInternal);
  }
}

// What the libraries have to say comes out under the program's name, and
// OpenCV's own log is silenced: errors are reported once, as one line naming
// the file, and OpenCV's would repeat them.
inline void SpeakAs(const char* name) {
  SetLogSink([name](LogLevel, std::string_view message) {
    std::fprintf(stderr, "%s: %.*s\n", name, static_cast<int>(message.size()), message.data());
  });
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

// Parses the command line into `app`'s options: nothing when the program is
// to go on; otherwise its exit code, after --help or --version (0) or a
// wrong command line (one line, kExitBadInput).
inline std::optional<int> ParseCommandLine(const char* name, CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    return ReportFailure(name, std::string(e.what()) + " (see --help)", kExitBadInput);
  }
  return std::nullopt;
}

// A program without subcommands (the benchmarks): speaking as `name`, the
// command line parsed into `app`, then `action` run as RunReportingErrors runs it.
inline int RunProgram(const char* name, CLI::App& app, int argc, char** argv,
                      const Action& action) {
  SpeakAs(name);
  if (const std::optional<int> code = ParseCommandLine(name, app, argc, argv)) return *code;
  return RunReportingErrors(name, action);
}

// Runs the action chosen on the command line. `top_level`, when given, registers
// options on the tool itself and runs when no subcommand is named.
inline int RunTool(const char* name, const char* description,
                   std::initializer_list<AddCommand> commands, int argc, char** argv,
                   AddCommand top_level = nullptr) {
  CLI::App app{description, name};
  app.set_version_flag(
      "--version", fmt::format("{} {} (commit {})", name, HANDPOSE_VERSION, HANDPOSE_GIT_COMMIT));
  SpeakAs(name);
  std::map<CLI::App*, Action> actions;
  for (AddCommand add : commands) {
    const size_t before = app.get_subcommands({}).size();
    Action action = add(app);
    actions[app.get_subcommands({})[before]] = std::move(action);
  }
  Action default_action;
  if (top_level != nullptr) {
    default_action = top_level(app);
    app.require_subcommand(0, 1);
  } else {
    app.require_subcommand(1);
  }
  if (const std::optional<int> code = ParseCommandLine(name, app, argc, argv)) return *code;
  return RunReportingErrors(name, [&]() {
    for (auto& [command, action] : actions) {
      if (command->parsed()) return action();
    }
    if (default_action) return default_action();
    return ReportFailure(name, "no command given (see --help)", kExitBadInput);
  });
}

}  // namespace handpose::cli
