// handmatch eval-file --estimate E.jsonl --truth ground_truth.jsonl [--json]
#include <cstdio>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/eval/error_report.h"

namespace handpose::cli {

Action AddEvalFileCommand(CLI::App& app) {
  auto estimate = std::make_shared<std::string>();
  auto truth = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "eval-file", "compare a handmatch run's output with a clip's ground truth, per DOF");
  cmd->add_option("--estimate", *estimate, "handmatch run --out FILE.jsonl")->required();
  cmd->add_option("--truth", *truth, "ground_truth.jsonl of the clip")->required();
  cmd->add_flag("--json", *json, "print JSON");
  return [=]() {
    const auto gt = ReadGroundTruth(*truth);
    std::vector<long long> frames;
    const auto est = ReadEstimate(*estimate, &frames);
    ErrorReport report;
    for (const auto& [frame, pose] : gt) {
      const auto it = est.find(frame);
      report.Add(pose, it == est.end() ? nullptr : &it->second);
    }
    if (report.frames() == 0) throw InputError(*truth, "no frame of the truth is in the estimate");
    std::printf("%s\n", *json ? report.Json().c_str() : report.Table().c_str());
    return 0;
  };
}

}  // namespace handpose::cli
