// The evaluation of the whole pipeline from pixels against a test set's ground
// truth (handdb testset): per clip, per pose source, subject and condition; with
// two baselines run on the same frames — always answering the database's mean
// pose, and the paper's setting (stage 2 on the other camera, the nearest entry,
// no filter) — and the oracle: the database entry nearest the truth in joint
// space, the best any lookup in this database could do, so that lookup and
// what lies beyond it are judged apart. The headline is the "synergy" set:
// natural motion from a model other than the one that made the database.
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
  ErrorReport oracle;  // the entry nearest the truth over the 21 angles (degrees, L2)
  double seconds = 0;  // pipeline time of `ours`, all frame pairs
  int pairs = 0;       // frame pairs processed (background frames excluded)
  // Extraction judged apart: the IoU of each view's mask with the true
  // hand-and-forearm mask (frames with a hand, both cameras).
  std::vector<float> mask_iou;
  // Hand-free frames (the "handfree" set) and those taken for a hand.
  long long free_frames = 0, false_hands = 0;
  // Placement detection on the clip's first masks and on their three flips (a
  // left hand, a camera on the other side): each should be told as itself.
  int placements_right = 0, placements_wrong = 0, placements_undecided = 0;
  double min_placement_margin = -1;  // of the right answers (-1: none)
  double MedianIou() const;          // -1 when there is none
};

struct Evaluation {
  std::string db_path, testset_dir;
  uint64_t db_entries = 0;
  std::vector<ClipEvaluation> clips;
  // Merged reports by group: "natural", "natural/subject=large", "uniform/condition=placed", ...
  std::map<std::string, ClipEvaluation> groups;
  double fps() const;  // frame pairs per second of the pipeline, over all clips
};

struct EvaluationOptions {
  bool check_placement = true;  // placement detection judged on every clip with a hand
  // Each clip's frames undistorted with the rig it was rendered through (its
  // rig.yaml, standing in for the cameras' calibration), as handmatch run
  // --cameras does.
  bool undistort = false;
};

// Runs every clip of testset_dir/testset.json. Throws InputError on a bad test set.
Evaluation Evaluate(const PoseDatabase& db, const std::string& db_path,
                    const std::string& testset_dir, const EstimatorOptions& options,
                    const EvaluationOptions& evaluation = {});

// The pose sets in the order they are reported, the headline first.
const std::vector<std::string>& ReportedSets();
// The headline group: "synergy" when the test set has it, else "natural" (nullptr: neither).
const ClipEvaluation* Headline(const Evaluation& evaluation);

// Writes report.md, report.json and PNG plots into report_dir.
void WriteEvaluationReport(const Evaluation& evaluation, const std::string& report_dir);

}  // namespace handpose
