#include "handpose/eval/evaluation.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/eval/plots.h"
#include "handpose/matcher/pipeline.h"

namespace handpose {
namespace {

// Collects the pose of every frame pair with a hand.
class PoseCollector : public FrameSink {
 public:
  void Consume(FrameResult* r) override {
    if (r->estimate.hand) poses[r->input->index] = r->estimate.pose;
  }
  std::map<long long, HandPose> poses;
};

// Runs the pipeline over one clip: the background from its first hand-free
// frames, then every frame pair. Returns frame -> estimate (frames with a hand).
std::map<long long, HandPose> RunClip(const PoseDatabase& db, const HandModel& model,
                                      const EstimatorOptions& options, const std::string& dir,
                                      int background_frames, double* seconds, int* pairs) {
  CameraSourceOptions source_options;
  source_options.background_frames = background_frames;
  CameraStereoSource source(dir + "/cam0.avi", dir + "/cam1.avi", source_options);
  PoseEstimator estimator(db, options);
  Pipeline pipeline(&source, &estimator, model, PipelineOptions{});
  PoseCollector collector;
  pipeline.AddSink(&collector);
  const PipelineSummary summary = pipeline.Run();
  *seconds = summary.latency_us * 1e-6;
  *pairs = static_cast<int>(summary.frames);
  return collector.poses;
}

void Merge(const ClipEvaluation& clip, ClipEvaluation* into) {
  for (size_t i = 0; i < clip.ours.frames(); ++i) {
    const auto& truth = clip.ours.truths()[i];
    into->ours.Add(truth, clip.ours.found_flags()[i] ? &clip.ours.estimates()[i] : nullptr);
    into->paper.Add(truth, clip.paper.found_flags()[i] ? &clip.paper.estimates()[i] : nullptr);
    into->mean_pose.Add(truth, &clip.mean_pose.estimates()[i]);
  }
  into->seconds += clip.seconds;
  into->pairs += clip.pairs;
}

}  // namespace

double Evaluation::fps() const {
  double seconds = 0;
  int pairs = 0;
  for (const auto& c : clips) seconds += c.seconds, pairs += c.pairs;
  return seconds > 0 ? pairs / seconds : 0;
}

Evaluation Evaluate(const PoseDatabase& db, const std::string& db_path,
                    const std::string& testset_dir, const EstimatorOptions& options) {
  const std::string index_path = testset_dir + "/testset.json";
  std::ifstream in(index_path);
  if (!in)
    throw InputError(index_path, "cannot open (is this a folder written by handdb testset?)");
  nlohmann::json index;
  try {
    in >> index;
  } catch (const nlohmann::json::exception&) {
    throw InputError(index_path, "not JSON");
  }
  if (index.value("format", "") != "handpose-testset" || !index.contains("clips")) {
    throw InputError(index_path, "not a handpose test set index");
  }
  // The pipeline passes on the joints of each estimate; the angles are what is judged.
  const HandModel model =
      HandModel::Load(DefaultMeshPath(), HandShape::FromJson(db.header().hand_shape, db_path));
  Evaluation ev;
  ev.db_path = db_path;
  ev.testset_dir = testset_dir;
  ev.db_entries = db.size();
  // The mean pose of the database: the estimator that knows nothing.
  HandPose mean_pose;
  for (uint64_t i = 0; i < db.size(); ++i) {
    for (int d = 0; d < kNumDofs; ++d) mean_pose.deg[d] += db.angles()[i * kNumDofs + d];
  }
  for (double& a : mean_pose.deg) a /= std::max<uint64_t>(1, db.size());
  EstimatorOptions paper = options;
  paper.search.cells = Stage2Cells::kOtherCamera;
  paper.blend = false;
  paper.filter.enabled = false;
  for (const auto& c : index["clips"]) {
    ClipEvaluation clip;
    clip.dir = c.value("dir", "");
    clip.set = c.value("set", "");
    clip.subject = c.value("subject", "");
    clip.condition = c.value("condition", "");
    const std::string dir = testset_dir + "/" + clip.dir;
    const int k = c.value("background_frames", 10);
    const auto truth = ReadGroundTruth(dir + "/ground_truth.jsonl");
    const auto ours = RunClip(db, model, options, dir, k, &clip.seconds, &clip.pairs);
    double unused_s;
    int unused_n;
    const auto theirs = RunClip(db, model, paper, dir, k, &unused_s, &unused_n);
    for (const auto& [frame, pose] : truth) {
      const auto a = ours.find(frame), b = theirs.find(frame);
      clip.ours.Add(pose, a == ours.end() ? nullptr : &a->second);
      clip.paper.Add(pose, b == theirs.end() ? nullptr : &b->second);
      clip.mean_pose.Add(pose, &mean_pose);
    }
    LogInfo("eval {:<28} finger MAE {:5.2f} (paper setting {:5.2f}, mean pose {:5.2f}), hand {}/{}",
            clip.dir, clip.ours.FingerMae(), clip.paper.FingerMae(), clip.mean_pose.FingerMae(),
            clip.ours.found(), clip.ours.frames());
    for (const std::string& group : {clip.set, clip.set + "/subject=" + clip.subject,
                                     clip.set + "/condition=" + clip.condition}) {
      ClipEvaluation& g = ev.groups[group];
      g.set = clip.set;
      Merge(clip, &g);
    }
    ev.clips.push_back(std::move(clip));
  }
  if (ev.clips.empty()) throw InputError(index_path, "the test set has no clips");
  return ev;
}

void WriteEvaluationReport(const Evaluation& ev, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir, "cannot create the report folder");
  std::string md = fmt::format(
      "# Evaluation\n\nDatabase `{}` ({} entries), test set `{}`: {} clips, "
      "the pipeline at {:.0f} frame pairs/s (one thread).\n\n",
      ev.db_path, ev.db_entries, ev.testset_dir, ev.clips.size(), ev.fps());
  md +=
      "Errors are estimate - truth in degrees: mean (signed, as the paper reports), sd, mean "
      "absolute error (MAE) and 95th percentile of the absolute error. *Paper* is the paper's "
      "setting on the same frames (stage 2 on the other camera, the nearest entry, no filter); "
      "*mean pose* always answers the database's mean pose.\n\n";
  nlohmann::ordered_json json;
  json["database"] = ev.db_path;
  json["entries"] = ev.db_entries;
  json["testset"] = ev.testset_dir;
  json["fps"] = ev.fps();
  for (const std::string set : {"natural", "uniform"}) {
    const auto it = ev.groups.find(set);
    if (it == ev.groups.end()) continue;
    const ClipEvaluation& g = it->second;
    const auto ours = g.ours.Stats(), paper = g.paper.Stats(), mean = g.mean_pose.Stats();
    md += fmt::format("## {} poses ({} frames, hand found in {:.1f}%)\n\n", set, g.ours.frames(),
                      100.0 * g.ours.found() / std::max<size_t>(1, g.ours.frames()));
    const int pip = static_cast<int>(Dof::kIndexPipFlexion),
              cm = static_cast<int>(Dof::kThumbCmFlexion);
    md += fmt::format(
        "Index PIP {:.2f} +/- {:.2f}, thumb CM {:.2f} +/- {:.2f} (mean +/- sd; the paper: "
        "0.45 +/- 14.57 and 4.7 +/- 10.82). Finger DOFs MAE {:.2f} (paper setting {:.2f}, "
        "mean pose {:.2f}).\n\n",
        ours[pip].mean, ours[pip].sd, ours[cm].mean, ours[cm].sd, g.ours.FingerMae(),
        g.paper.FingerMae(), g.mean_pose.FingerMae());
    md +=
        "| DOF | mean | sd | MAE | p95 | paper MAE | mean-pose MAE | estimates it |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (int d = 0; d < kNumDofs; ++d) {
      // A DOF whose error is not clearly below always answering the mean is not estimated.
      const bool estimated = ours[d].mae < 0.8 * mean[d].mae;
      md += fmt::format("| {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} |\n",
                        DofTable()[d].name, ours[d].mean, ours[d].sd, ours[d].mae, ours[d].p95,
                        paper[d].mae, mean[d].mae, estimated ? "yes" : "no");
    }
    md +=
        "\n| group | frames | hand found | finger MAE | paper MAE | mean-pose MAE "
        "|\n|---|---|---|---|---|---|\n";
    for (const auto& [name, grp] : ev.groups) {
      if (grp.set != set) continue;
      md +=
          fmt::format("| {} | {} | {:.1f}% | {:.2f} | {:.2f} | {:.2f} |\n", name, grp.ours.frames(),
                      100.0 * grp.ours.found() / std::max<size_t>(1, grp.ours.frames()),
                      grp.ours.FingerMae(), grp.paper.FingerMae(), grp.mean_pose.FingerMae());
      json["groups"][name] = {{"frames", grp.ours.frames()},
                              {"found", grp.ours.found()},
                              {"finger_mae", grp.ours.FingerMae()},
                              {"paper_finger_mae", grp.paper.FingerMae()},
                              {"mean_pose_finger_mae", grp.mean_pose.FingerMae()}};
    }
    md += "\n";
    json["sets"][set] = nlohmann::json::parse(g.ours.Json());
    json["sets"][set]["paper"] = nlohmann::json::parse(g.paper.Json());
    json["sets"][set]["mean_pose"] = nlohmann::json::parse(g.mean_pose.Json());
    // Error histograms per DOF.
    std::vector<cv::Mat> hist;
    for (int d = 0; d < kNumDofs; ++d) {
      hist.push_back(
          Histogram(fmt::format("{} error", DofTable()[d].name), g.ours.Errors(d), -60, 60));
    }
    WriteImage(fmt::format("{}/errors_{}.png", dir, set), Tile(hist, 7));
    md += fmt::format("![error histograms](errors_{}.png)\n\n", set);
  }
  // Estimated and true angles over the frames of the first natural clip (the paper's Figure 8).
  for (const ClipEvaluation& clip : ev.clips) {
    if (clip.set != "natural") continue;
    std::vector<cv::Mat> plots;
    for (const Dof dof : {Dof::kIndexPipFlexion, Dof::kThumbCmFlexion}) {
      const int d = static_cast<int>(dof);
      Series truth{"truth", {}, {40, 40, 40}}, ours{"estimate", {}, {30, 120, 230}},
          paper{"paper setting", {}, {60, 170, 60}};
      for (size_t i = 0; i < clip.ours.frames(); ++i) {
        truth.values.push_back(clip.ours.truths()[i].deg[d]);
        ours.values.push_back(clip.ours.found_flags()[i] ? clip.ours.estimates()[i].deg[d] : NAN);
        paper.values.push_back(clip.paper.found_flags()[i] ? clip.paper.estimates()[i].deg[d]
                                                           : NAN);
      }
      plots.push_back(LinePlot(fmt::format("{}: {}", clip.dir, DofTable()[d].name), "degrees",
                               {truth, paper, ours}));
    }
    WriteImage(dir + "/angles_over_time.png", Tile(plots, 1));
    md += "![angles over time](angles_over_time.png)\n";
    break;
  }
  std::ofstream(dir + "/report.md") << md;
  std::ofstream(dir + "/report.json") << json.dump(2) << "\n";
}

}  // namespace handpose
