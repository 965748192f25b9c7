// handmatch eval-file --estimate E.jsonl --truth ground_truth.jsonl [--json]
#include <nlohmann/json.hpp>

#include <cstdio>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/eval/arm_report.h"
#include "handpose/eval/error_report.h"

namespace handpose::cli {

Action AddEvalFileCommand(CLI::App& app) {
  auto estimate = std::make_shared<std::string>();
  auto truth = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "eval-file",
      "compare a handmatch run's output with a clip's ground truth, per DOF (and the arm "
      "pose, when the clip moves the arm and the run has --arm)");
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
    const auto true_arms = ReadArms(*truth);
    const auto estimated_arms = ReadArms(*estimate);
    ArmReport arm;
    for (const auto& [frame, a] : true_arms) {
      if (gt.count(frame) == 0) continue;  // a camera failure: no pose to compare with
      const auto it = estimated_arms.find(frame);
      arm.Add(a, it == estimated_arms.end() ? nullptr : &it->second);
    }
    if (*json) {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(report.Json());
      if (arm.frames() > 0) j["arm"] = nlohmann::ordered_json::parse(arm.Json());
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s\n", report.Table().c_str());
      if (arm.frames() > 0) std::printf("\n%s\n", arm.Table().c_str());
    }
    return 0;
  };
}

}  // namespace handpose::cli
