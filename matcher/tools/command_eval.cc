// handmatch eval --db DB.h5 --testset DIR [--out REPORT_DIR]
#include <cstdio>

#include "commands.h"
#include "handpose/eval/evaluation.h"

namespace handpose::cli {

Action AddEvalCommand(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  auto testset = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("eval_report");
  auto max_finger_mae = std::make_shared<double>(-1);
  auto options = std::make_shared<EstimatorOptions>();
  auto threshold = std::make_shared<float>(options->search.thresholds[0]);
  CLI::App* cmd = app.add_subcommand(
      "eval", "run the pipeline on a test set (handdb testset) and report the errors");
  cmd->add_option("--db", *db, "pose database")->required();
  cmd->add_option("--testset", *testset, "folder written by handdb testset")->required();
  cmd->add_option("--out", *out, "report folder (report.md, report.json, PNG plots)")
      ->capture_default_str();
  cmd->add_option("--threshold", *threshold, "stage-1 threshold on each proportion")
      ->capture_default_str();
  cmd->add_option("--min-candidates", options->search.min_candidates)->capture_default_str();
  AddSearchOptions(cmd, &options->search);
  AddResultOptions(cmd, options.get());
  AddTimeOptions(cmd, options.get());
  AddRefineOptions(cmd, &options->refine);
  AddExtractorOptions(cmd, &options->extractor);
  auto no_placement = std::make_shared<bool>(false);
  cmd->add_flag("--no-placement-check", *no_placement,
                "skip judging placement detection on each clip and its flips");
  auto undistort = std::make_shared<bool>(false);
  cmd->add_flag("--undistort", *undistort,
                "undistort each clip's frames with the rig it was rendered through (its rig.yaml), "
                "as handmatch run --cameras does");
  cmd->add_option("--max-finger-mae", *max_finger_mae,
                  "exit 1 when the headline set's finger MAE (synergy, else natural) is above "
                  "this (for CI)");
  return [=]() {
    const PoseDatabase database = PoseDatabase::Open(*db);
    EstimatorOptions o = *options;
    o.search.thresholds = {*threshold, *threshold, *threshold};
    const Evaluation ev = Evaluate(database, *db, *testset, o, {!*no_placement, *undistort});
    WriteEvaluationReport(ev, *out);
    std::printf("wrote %s/report.md\n", out->c_str());
    for (const auto& [name, g] : ev.groups) {
      if (g.set == "handfree") {
        std::printf("%-28s hand-free frames %5lld  false hands %5.2f%%\n", name.c_str(),
                    g.free_frames, 100.0 * g.false_hands / std::max<long long>(1, g.free_frames));
        continue;
      }
      std::printf(
          "%-28s frames %5zu  hand %5.1f%%  finger MAE %6.2f  (paper setting %6.2f, mean pose "
          "%6.2f, oracle %6.2f)  mask IoU %.3f  placement %d/%d/%d\n",
          name.c_str(), g.ours.frames(),
          100.0 * g.ours.found() / std::max<size_t>(1, g.ours.frames()), g.ours.FingerMae(),
          g.paper.FingerMae(), g.mean_pose.FingerMae(), g.oracle.FingerMae(), g.MedianIou(),
          g.placements_right, g.placements_wrong, g.placements_undecided);
    }
    std::printf("pipeline %.0f frame pairs/s\n", ev.fps());
    const ClipEvaluation* headline = Headline(ev);
    if (headline != nullptr) {
      std::printf("headline (%s): finger MAE %.2f, oracle %.2f, mean pose %.2f\n",
                  headline->set == "synergy" ? "natural motion out of the database's prior"
                                             : "the database's own prior",
                  headline->ours.FingerMae(), headline->oracle.FingerMae(),
                  headline->mean_pose.FingerMae());
    }
    if (*max_finger_mae > 0 && headline != nullptr &&
        headline->ours.FingerMae() > *max_finger_mae) {
      std::fprintf(stderr, "handmatch: finger MAE %.2f exceeds the bound %.2f\n",
                   headline->ours.FingerMae(), *max_finger_mae);
      return 1;
    }
    return 0;
  };
}

}  // namespace handpose::cli
