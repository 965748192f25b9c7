#include "handpose/eval/evaluation.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/eval/plots.h"
#include "handpose/eval/test_set_index.h"
#include "handpose/matcher/pipeline.h"
#include "handpose/matcher/placement.h"

namespace handpose {
namespace {

// What one run over a clip gives: the pose of every frame pair with a hand;
// with `judge_masks`, also the masks' agreement with the true masks and the
// hands found where there is none (the truth has no hand).
class ClipRecorder : public FrameSink {
 public:
  ClipRecorder(const std::string& dir, bool judge_masks) : dir_(dir), judge_masks_(judge_masks) {}
  void Consume(FrameResult* r) override {
    if (r->estimate.hand) poses[r->input->index] = r->estimate.pose;
    if (!judge_masks_ || r->masks == nullptr) return;
    bool any_truth = false, truth_has_hand = false;
    for (int cam = 0; cam < 2; ++cam) {
      const std::string path = fmt::format("{}/masks/cam{}/{:06d}.png", dir_, cam, r->input->index);
      if (!std::filesystem::exists(path)) continue;
      any_truth = true;
      const cv::Mat truth = ReadImage(path, cv::IMREAD_GRAYSCALE);
      const cv::Mat& got = (*r->masks)[cam];
      if (truth.size() != got.size()) continue;
      const int t = cv::countNonZero(truth);
      if (t == 0) continue;
      truth_has_hand = true;
      cv::bitwise_and(truth, got, both_);
      cv::bitwise_or(truth, got, either_);
      iou.push_back(static_cast<float>(cv::countNonZero(both_)) /
                    static_cast<float>(std::max(1, cv::countNonZero(either_))));
    }
    if (truth_has_hand && first_masks.size() < static_cast<size_t>(kPlacementFrames)) {
      first_masks.push_back({(*r->masks)[0].clone(), (*r->masks)[1].clone()});
    }
    if (any_truth && !truth_has_hand) {
      ++free_frames;
      false_hands += r->estimate.hand;
    }
  }
  std::map<long long, HandPose> poses;
  std::vector<float> iou;
  long long free_frames = 0, false_hands = 0;
  std::vector<std::array<cv::Mat, 2>> first_masks;  // of frames with a hand

 private:
  std::string dir_;
  bool judge_masks_;
  cv::Mat both_, either_;
};

// Runs the pipeline over one clip: the background from its first hand-free
// frames, then every frame pair; the masks judged when asked (once a clip is enough).
ClipRecorder RunClip(const PoseDatabase& db, const HandModel& model,
                     const EstimatorOptions& options, const std::string& dir, int background_frames,
                     bool undistort, bool judge_masks, double* seconds, int* pairs) {
  CameraSourceOptions source_options;
  source_options.background_frames = background_frames;
  if (undistort) source_options.cameras_rig = dir + "/rig.yaml";
  CameraStereoSource source(dir + "/cam0.avi", dir + "/cam1.avi", source_options);
  PoseEstimator estimator(db, options);
  Pipeline pipeline(&source, &estimator, model, PipelineOptions{});
  ClipRecorder recorder(dir, judge_masks);
  pipeline.AddSink(&recorder);
  const PipelineSummary summary = pipeline.Run();
  *seconds = summary.latency_us * 1e-6;
  *pairs = static_cast<int>(summary.frames);
  return recorder;
}

// Placement detection on the clip's masks as they are (the database's
// placement) and flipped (each flip is then the right answer).
void CheckPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                    const std::vector<std::array<cv::Mat, 2>>& masks, ClipEvaluation* clip) {
  if (masks.empty()) return;
  for (int combo = 0; combo < 4; ++combo) {
    const std::array<bool, 2> truth{(combo & 1) != 0, (combo & 2) != 0};
    std::vector<std::array<cv::Mat, 2>> flipped(masks.size());
    for (size_t i = 0; i < masks.size(); ++i) {
      for (int cam = 0; cam < 2; ++cam) {
        if (truth[cam]) {
          cv::flip(masks[i][cam], flipped[i][cam], 1);  // a copy: the masks stay as they are
        } else {
          flipped[i][cam] = masks[i][cam];
        }
      }
    }
    const Placement p = DetectPlacement(db, options, flipped);
    if (!p.decided) {
      ++clip->placements_undecided;
    } else if (p.mirror == truth) {
      ++clip->placements_right;
      if (clip->min_placement_margin < 0 || p.margin < clip->min_placement_margin) {
        clip->min_placement_margin = p.margin;
      }
    } else {
      ++clip->placements_wrong;
    }
  }
}

// The entry nearest `truth` over the 21 angles: a brute-force scan (about 8 ms
// over 771k entries), done once per true frame.
HandPose NearestEntry(const PoseDatabase& db, const HandPose& truth) {
  std::array<float, kNumDofs> t;
  for (int d = 0; d < kNumDofs; ++d) t[d] = static_cast<float>(truth.deg[d]);
  const float* a = db.angles();
  float best = std::numeric_limits<float>::infinity();
  uint64_t nearest = 0;
  for (uint64_t i = 0; i < db.size(); ++i, a += kNumDofs) {
    float d2 = 0;
    for (int d = 0; d < kNumDofs; ++d) d2 += (a[d] - t[d]) * (a[d] - t[d]);
    if (d2 < best) best = d2, nearest = i;
  }
  return db.Pose(nearest);
}

void Merge(const ClipEvaluation& clip, ClipEvaluation* into) {
  for (size_t i = 0; i < clip.ours.frames(); ++i) {
    const auto& truth = clip.ours.truths()[i];
    into->ours.Add(truth, clip.ours.found_flags()[i] ? &clip.ours.estimates()[i] : nullptr);
    into->paper.Add(truth, clip.paper.found_flags()[i] ? &clip.paper.estimates()[i] : nullptr);
    into->mean_pose.Add(truth, &clip.mean_pose.estimates()[i]);
    into->oracle.Add(truth, &clip.oracle.estimates()[i]);
  }
  into->seconds += clip.seconds;
  into->pairs += clip.pairs;
  into->mask_iou.insert(into->mask_iou.end(), clip.mask_iou.begin(), clip.mask_iou.end());
  into->free_frames += clip.free_frames;
  into->false_hands += clip.false_hands;
  into->placements_right += clip.placements_right;
  into->placements_wrong += clip.placements_wrong;
  into->placements_undecided += clip.placements_undecided;
  if (clip.min_placement_margin >= 0 &&
      (into->min_placement_margin < 0 || clip.min_placement_margin < into->min_placement_margin)) {
    into->min_placement_margin = clip.min_placement_margin;
  }
}

}  // namespace

double ClipEvaluation::MedianIou() const {
  if (mask_iou.empty()) return -1;
  std::vector<float> v = mask_iou;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Evaluation::fps() const {
  double seconds = 0;
  int pairs = 0;
  for (const auto& c : clips) seconds += c.seconds, pairs += c.pairs;
  return seconds > 0 ? pairs / seconds : 0;
}

Evaluation Evaluate(const PoseDatabase& db, const std::string& db_path,
                    const std::string& testset_dir, const EstimatorOptions& options,
                    const EvaluationOptions& evaluation) {
  const std::vector<TestSetClip> index = ReadTestSetIndex(testset_dir);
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
  paper.search.method = SearchMethod::kPaper;
  paper.search.cells = Stage2Cells::kOtherCamera;
  paper.blend = false;  // and so no regression
  paper.filter.enabled = false;
  paper.refine.enabled = false;  // the paper has no fit
  for (const TestSetClip& c : index) {
    ClipEvaluation clip;
    clip.dir = c.dir;
    clip.set = c.set;
    clip.subject = c.subject;
    clip.condition = c.condition;
    const std::string dir = testset_dir + "/" + clip.dir;
    const int k = c.background_frames;
    const auto truth = ReadGroundTruth(dir + "/ground_truth.jsonl");
    const bool undistort = evaluation.undistort;
    const ClipRecorder ours =
        RunClip(db, model, options, dir, k, undistort, true, &clip.seconds, &clip.pairs);
    double unused_s;
    int unused_n;
    const ClipRecorder theirs =
        RunClip(db, model, paper, dir, k, undistort, false, &unused_s, &unused_n);
    for (const auto& [frame, pose] : truth) {
      const auto a = ours.poses.find(frame), b = theirs.poses.find(frame);
      clip.ours.Add(pose, a == ours.poses.end() ? nullptr : &a->second);
      clip.paper.Add(pose, b == theirs.poses.end() ? nullptr : &b->second);
      clip.mean_pose.Add(pose, &mean_pose);
      const HandPose nearest = NearestEntry(db, pose);
      clip.oracle.Add(pose, &nearest);
    }
    clip.mask_iou = ours.iou;
    clip.free_frames = ours.free_frames;
    clip.false_hands = ours.false_hands;
    if (evaluation.check_placement) CheckPlacement(db, options, ours.first_masks, &clip);
    LogInfo(
        "eval {:<28} finger MAE {:5.2f} (paper setting {:5.2f}, mean pose {:5.2f}, oracle "
        "{:5.2f}), hand {}/{}, mask IoU {:.3f}{}{}",
        clip.dir, clip.ours.FingerMae(), clip.paper.FingerMae(), clip.mean_pose.FingerMae(),
        clip.oracle.FingerMae(), clip.ours.found(), clip.ours.frames(), clip.MedianIou(),
        clip.free_frames > 0
            ? fmt::format(", false hands {}/{}", clip.false_hands, clip.free_frames)
            : "",
        clip.placements_right + clip.placements_wrong + clip.placements_undecided > 0
            ? fmt::format(", placement right {} wrong {} undecided {}", clip.placements_right,
                          clip.placements_wrong, clip.placements_undecided)
            : "");
    for (const std::string& group : {clip.set, clip.set + "/subject=" + clip.subject,
                                     clip.set + "/condition=" + clip.condition}) {
      ClipEvaluation& g = ev.groups[group];
      g.set = clip.set;
      Merge(clip, &g);
    }
    ev.clips.push_back(std::move(clip));
  }
  return ev;
}

const std::vector<std::string>& ReportedSets() {
  static const std::vector<std::string> sets = {"synergy", "natural", "uniform"};
  return sets;
}

const ClipEvaluation* Headline(const Evaluation& ev) {
  for (const char* set : {"synergy", "natural"}) {
    const auto it = ev.groups.find(set);
    if (it != ev.groups.end()) return &it->second;
  }
  return nullptr;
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
      "*mean pose* always answers the database's mean pose; *oracle* is the database entry "
      "nearest the truth over the 21 angles, the best an answer that is one of its entries could "
      "be (the local regression moves between them). *synergy* poses come "
      "from a natural-motion model written apart from the database's prior (out of its "
      "distribution: the headline); *natural* ones from the prior itself.\n\n";
  nlohmann::ordered_json json;
  json["database"] = ev.db_path;
  json["entries"] = ev.db_entries;
  json["testset"] = ev.testset_dir;
  json["fps"] = ev.fps();
  for (const std::string& set : ReportedSets()) {
    const auto it = ev.groups.find(set);
    if (it == ev.groups.end()) continue;
    const ClipEvaluation& g = it->second;
    const auto ours = g.ours.Stats(), paper = g.paper.Stats(), mean = g.mean_pose.Stats(),
               oracle = g.oracle.Stats();
    md += fmt::format("## {} poses ({} frames, hand found in {:.1f}%)\n\n", set, g.ours.frames(),
                      100.0 * g.ours.found() / std::max<size_t>(1, g.ours.frames()));
    const int pip = static_cast<int>(Dof::kIndexPipFlexion),
              cm = static_cast<int>(Dof::kThumbCmFlexion);
    md += fmt::format(
        "Index PIP {:.2f} +/- {:.2f}, thumb CM {:.2f} +/- {:.2f} (mean +/- sd; the paper: "
        "0.45 +/- 14.57 and 4.7 +/- 10.82). Finger DOFs MAE {:.2f} (paper setting {:.2f}, "
        "mean pose {:.2f}, oracle {:.2f}).\n\n",
        ours[pip].mean, ours[pip].sd, ours[cm].mean, ours[cm].sd, g.ours.FingerMae(),
        g.paper.FingerMae(), g.mean_pose.FingerMae(), g.oracle.FingerMae());
    md +=
        "| DOF | mean | sd | MAE | p95 | paper MAE | mean-pose MAE | oracle MAE | estimates it |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
    for (int d = 0; d < kNumDofs; ++d) {
      // A DOF whose error is not clearly below always answering the mean is not estimated.
      const bool estimated = ours[d].mae < 0.8 * mean[d].mae;
      md += fmt::format(
          "| {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} |\n",
          DofTable()[d].name, ours[d].mean, ours[d].sd, ours[d].mae, ours[d].p95, paper[d].mae,
          mean[d].mae, oracle[d].mae, estimated ? "yes" : "no");
    }
    md +=
        "\n| group | frames | hand found | finger MAE | paper MAE | mean-pose MAE | oracle MAE | "
        "mask IoU (median) | placement right / wrong / undecided (least margin) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [name, grp] : ev.groups) {
      if (grp.set != set) continue;
      md += fmt::format(
          "| {} | {} | {:.1f}% | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {} / {} / {} "
          "({:.0f}%) |\n",
          name, grp.ours.frames(),
          100.0 * grp.ours.found() / std::max<size_t>(1, grp.ours.frames()), grp.ours.FingerMae(),
          grp.paper.FingerMae(), grp.mean_pose.FingerMae(), grp.oracle.FingerMae(), grp.MedianIou(),
          grp.placements_right, grp.placements_wrong, grp.placements_undecided,
          100 * grp.min_placement_margin);
      json["groups"][name] = {{"frames", grp.ours.frames()},
                              {"found", grp.ours.found()},
                              {"finger_mae", grp.ours.FingerMae()},
                              {"paper_finger_mae", grp.paper.FingerMae()},
                              {"mean_pose_finger_mae", grp.mean_pose.FingerMae()},
                              {"oracle_finger_mae", grp.oracle.FingerMae()},
                              {"mask_iou_median", grp.MedianIou()},
                              {"placements_right", grp.placements_right},
                              {"placements_wrong", grp.placements_wrong},
                              {"placements_undecided", grp.placements_undecided},
                              {"least_placement_margin", grp.min_placement_margin}};
    }
    md += "\n";
    json["sets"][set] = nlohmann::json::parse(g.ours.Json());
    json["sets"][set]["paper"] = nlohmann::json::parse(g.paper.Json());
    json["sets"][set]["mean_pose"] = nlohmann::json::parse(g.mean_pose.Json());
    json["sets"][set]["oracle"] = nlohmann::json::parse(g.oracle.Json());
    // Error histograms per DOF.
    std::vector<cv::Mat> hist;
    for (int d = 0; d < kNumDofs; ++d) {
      hist.push_back(
          Histogram(fmt::format("{} error", DofTable()[d].name), g.ours.Errors(d), -60, 60));
    }
    WriteImage(fmt::format("{}/errors_{}.png", dir, set), Tile(hist, 7));
    md += fmt::format("![error histograms](errors_{}.png)\n\n", set);
  }
  // Hand-free clips: every hand found there is a false one.
  for (const auto& [name, grp] : ev.groups) {
    if (grp.set != "handfree" || name == "handfree") continue;
    if (md.find("## Hand-free clips") == std::string::npos) {
      md +=
          "## Hand-free clips (the lighting drifting, an object crossing)\n\n"
          "| group | frames | false hands |\n|---|---|---|\n";
    }
    md += fmt::format("| {} | {} | {:.2f}% |\n", name, grp.free_frames,
                      100.0 * grp.false_hands / std::max<long long>(1, grp.free_frames));
    json["groups"][name] = {{"free_frames", grp.free_frames}, {"false_hands", grp.false_hands}};
  }
  md += "\n";
  // Estimated and true angles over the frames of the headline's first clip (the paper's Figure 8).
  const ClipEvaluation* headline = Headline(ev);
  for (const ClipEvaluation& clip : ev.clips) {
    if (headline == nullptr || clip.set != headline->set) continue;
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
