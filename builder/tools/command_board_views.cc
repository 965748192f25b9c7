// handdb board-views --out DIR [--rig RIG.yaml] [--board 9x6] [--square MM] [--views N] [--seed S]
#include "commands.h"
#include "handpose/builder/board_views.h"
#include "handpose/core/default_paths.h"

namespace handpose::cli {
namespace {

struct BoardViewsArgs {
  BoardViewsOptions options;
  std::string board = "9x6";
  double square_mm = 25;
};

}  // namespace

Action AddBoardViewsCommand(CLI::App& app) {
  auto a = std::make_shared<BoardViewsArgs>();
  a->options.rig_path = DefaultRigPath();
  CLI::App* cmd = app.add_subcommand(
      "board-views",
      "render chessboard views through both cameras of a rig (its distortion too), to test "
      "handmatch calibrate against the rig that made them");
  cmd->add_option("--out", a->options.out_dir, "new folder: cam0/, cam1/ and rig.yaml")->required();
  cmd->add_option("--rig", a->options.rig_path, "the rig (YAML, docs/rig.md)")
      ->capture_default_str();
  cmd->add_option("--board", a->board, "inner corners COLSxROWS (10 x 7 squares: 9x6)")
      ->capture_default_str();
  cmd->add_option("--square", a->square_mm, "square side, mm")->capture_default_str();
  cmd->add_option("--views", a->options.views, "frame pairs")->capture_default_str();
  cmd->add_option("--seed", a->options.seed, "board poses and noise")->capture_default_str();
  cmd->add_option("--noise", a->options.noise_sigma, "sensor noise, grey levels")
      ->capture_default_str();
  return [a]() {
    a->options.board = CalibrationBoard::Parse(a->board, a->square_mm / 1000, "--board");
    RenderBoardViews(a->options);
    return kExitOk;
  };
}

}  // namespace handpose::cli
