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
//   handdb board-views --out DIR [--rig RIG.yaml] [--board 9x6] [--square MM] [--views N]
//   handdb rgbd-clip --out DIR [--frames N] [--seed S] [--motion yaw|pitch|roll|flex] ...
#include "commands.h"

int main(int argc, char** argv) {
  return handpose::cli::RunTool(
      "handdb", "handdb: build, render and inspect two-camera hand pose databases",
      {handpose::cli::AddGridCommand, handpose::cli::AddBuildCommand,
       handpose::cli::AddMergeCommand, handpose::cli::AddInspectCommand,
       handpose::cli::AddDiffCommand, handpose::cli::AddVerifyCommand,
       handpose::cli::AddClipCommand, handpose::cli::AddTestSetCommand,
       handpose::cli::AddRgbdClipCommand, handpose::cli::AddFeaturesCommand,
       handpose::cli::AddRenderCommand, handpose::cli::AddBoardViewsCommand},
      argc, argv);
}
