// handmatch: the runtime estimator.
//   handmatch run --db DB.h5 --cam0 SRC --cam1 SRC [--out FILE.jsonl]
//   handmatch eval --db DB.h5 --testset DIR [--out REPORT_DIR]
//   handmatch eval-file --estimate FILE.jsonl --truth ground_truth.jsonl
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <map>

#include "commands.h"
#include "handpose/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"handmatch: two-camera hand pose estimation against a pose database"};
  app.require_subcommand(1);
  // Errors are reported once, as one line naming the file; OpenCV's own log would repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::map<CLI::App*, handpose::cli::Action> actions;
  const auto add = [&](handpose::cli::Action (*add_command)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    handpose::cli::Action action = add_command(app);
    actions[app.get_subcommands({})[before]] = std::move(action);
  };
  add(handpose::cli::AddRunCommand);
  add(handpose::cli::AddEvalCommand);
  add(handpose::cli::AddEvalFileCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [command, action] : actions) {
      if (command->parsed()) return action();
    }
  } catch (const handpose::InputError& e) {
    std::fprintf(stderr, "handmatch: %s\n", e.what());
    return 2;
  }
  return 2;
}
