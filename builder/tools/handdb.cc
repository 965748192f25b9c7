// handdb: build, render and inspect hand pose databases.
//   handdb grid GRID.yaml
//   handdb build --grid GRID.yaml --out DB.h5 [--threads N] [--shard I/N] [--resume]
//   handdb merge --out DB.h5 SHARD.h5...
//   handdb inspect DB.h5 [--entry K]
//   handdb diff A.h5 B.h5
//   handdb verify DB.h5 [--sample K]
//   handdb clip --out DIR [--frames N] [--seed S]
//   handdb testset --out DIR [--seed S] [--frames N]
//   handdb features MASK.png [--json]
//   handdb render --pose "index_pip_flexion=60,..." --camera 0 [--shaded] --out P.png
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <map>

#include "commands.h"
#include "handpose/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"handdb: build, render and inspect two-camera hand pose databases"};
  app.require_subcommand(1);
  // Errors are reported once, as one line naming the file; OpenCV's own log would repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::map<CLI::App*, handpose::cli::Action> actions;
  const auto add = [&](handpose::cli::Action (*add_command)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    handpose::cli::Action action = add_command(app);
    actions[app.get_subcommands({})[before]] = std::move(action);
  };
  add(handpose::cli::AddGridCommand);
  add(handpose::cli::AddBuildCommand);
  add(handpose::cli::AddMergeCommand);
  add(handpose::cli::AddInspectCommand);
  add(handpose::cli::AddDiffCommand);
  add(handpose::cli::AddVerifyCommand);
  add(handpose::cli::AddClipCommand);
  add(handpose::cli::AddTestSetCommand);
  add(handpose::cli::AddFeaturesCommand);
  add(handpose::cli::AddRenderCommand);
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
    std::fprintf(stderr, "handdb: %s\n", e.what());
    return 2;
  }
  return 2;
}
