// handdb grid FILE: the number of poses per pattern and in all, without rendering.
#include <cstdio>

#include <fmt/format.h>

#include "commands.h"
#include "handpose/builder/pose_grid.h"

namespace handpose::cli {

Action AddGridCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto max_poses = std::make_shared<uint64_t>(kDefaultMaxGridPoses);
  CLI::App* cmd = app.add_subcommand("grid", "count the poses of a grid file per pattern");
  cmd->add_option("grid", *path, "grid specification (YAML)")->required();
  AddMaxPosesOption(cmd, max_poses.get());
  return [path, max_poses]() {
    const PoseGrid grid = PoseGrid::Load(*path, *max_poses);
    std::printf("%-16s %-28s %10s\n", "pattern", "kind", "poses");
    for (const GridPattern& p : grid.patterns()) {
      std::string kind = p.sample.empty() ? "grid" : "sample:" + p.sample;
      if (p.decoupling > 0) kind += fmt::format(" decoupled {:g}", p.decoupling);
      if (p.sample.empty()) {
        kind += " ";
        for (size_t a = 0; a < p.axes.size(); ++a) {
          kind += (a ? "x" : "") + std::to_string(p.axes[a].stages());
        }
      }
      std::printf("%-16s %-28s %10llu\n", p.name.c_str(), kind.c_str(),
                  static_cast<unsigned long long>(p.size()));
    }
    std::printf("%-16s %-28s %10llu\n", "total", "", static_cast<unsigned long long>(grid.size()));
    return 0;
  };
}

}  // namespace handpose::cli
