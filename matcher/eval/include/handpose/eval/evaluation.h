// The evaluation of the whole pipeline from pixels against a test set's ground
// truth (handdb testset): per clip, per pose source, subject and condition; with
// two baselines run on the same frames — always answering the database's mean
// pose, and the paper's setting (stage 2 on the other camera, the nearest entry,
// no filter).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "handpose/eval/error_report.h"
#include "handpose/matcher/pose_estimator.h"

namespace handpose {

struct ClipEvaluation {
  std::string dir, set, subject, condition;
  ErrorReport ours, paper, mean_pose;
  double seconds = 0;  // pipeline time of `ours`, all frame pairs
  int pairs = 0;       // frame pairs processed (background frames excluded)
};

struct Evaluation {
  std::string db_path, testset_dir;
  uint64_t db_entries = 0;
  std::vector<ClipEvaluation> clips;
  // Merged reports by group: "natural", "natural/subject=large", "uniform/condition=placed", ...
  std::map<std::string, ClipEvaluation> groups;
  double fps() const;  // frame pairs per second of the pipeline, over all clips
};

// Runs every clip of testset_dir/testset.json. Throws InputError on a bad test set.
Evaluation Evaluate(const PoseDatabase& db, const std::string& db_path,
                    const std::string& testset_dir, const EstimatorOptions& options);

// Writes report.md, report.json and PNG plots into report_dir.
void WriteEvaluationReport(const Evaluation& evaluation, const std::string& report_dir);

}  // namespace handpose
