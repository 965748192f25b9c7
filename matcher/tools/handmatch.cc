// handmatch: the runtime estimator.
//   handmatch run --db DB.h5 --cam0 SRC --cam1 SRC [--out FILE.jsonl]
//   handmatch eval --db DB.h5 --testset DIR [--out REPORT_DIR]
//   handmatch eval-file --estimate FILE.jsonl --truth ground_truth.jsonl
//   handmatch calibrate --cam0 SRC --cam1 SRC --board 9x6 --square MM --out RIG.yaml
//   handmatch rgbd --input DIR|kinect [--out F.jsonl] [--robot barrett:DEV|udp:PORT]
//   handmatch rgbd-eval --input DIR
#include "commands.h"

int main(int argc, char** argv) {
  return handpose::cli::RunTool(
      "handmatch", "handmatch: two-camera hand pose estimation against a pose database",
      {
          handpose::cli::AddRunCommand,
          handpose::cli::AddEvalCommand,
          handpose::cli::AddEvalFileCommand,
          handpose::cli::AddCalibrateCommand,
#ifdef HANDPOSE_WITH_RGBD
          handpose::cli::AddRgbdCommand,
          handpose::cli::AddRgbdEvalCommand,
#endif
      },
      argc, argv);
}
