// Two camera frames to joint angles, end to end, on a rendered clip decoded into
// memory first (decoding is the camera's work, not ours): extraction, features,
// search and filter, single-threaded and with the two cameras on two threads,
// without and with the refinement (--refine), and single-threaded without the
// local regression (the blend of the k best); then extraction alone, for each
// extractor, in the same run. With --testset instead of --clip: extraction
// alone on every clip of a test set, a row each, and the worst (issue 12's
// target is for every clip).
//   build/bin/handdb clip --out CLIP --frames 300
//   build/bin/bench_pipeline --db DB.h5 --clip CLIP [--repeat 5] [--refine-repeat 1]
//   build/bin/bench_pipeline --testset TS [--repeat 5]

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include "handpose/core/cli_main.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/eval/test_set_index.h"
#include "handpose/matcher/hand_extractor.h"
#include "handpose/matcher/pipeline.h"
#include "handpose/matcher/stereo_source.h"

using namespace handpose;

// The same loop as handmatch run, on frames already decoded, with no sinks:
// one thread, then (with two_threads) the cameras on two; a row each, with the
// time per stage.
void PrintPipelineRows(const PoseDatabase& db, const std::vector<std::array<cv::Mat, 2>>& frames,
                       const std::array<BackgroundModel, 2>& background, const HandModel& model,
                       const EstimatorOptions& eo, const std::string& label, int repeat,
                       bool two_threads) {
  double single_fps = 0;
  for (const bool parallel : {false, true}) {
    if (parallel && !two_threads) break;
    MemoryStereoSource source(frames, background, 30.0, repeat);
    PoseEstimator estimator(db, eo);
    PipelineOptions o;
    o.parallel = parallel;
    Pipeline pipeline(&source, &estimator, model, o);
    const auto t0 = std::chrono::steady_clock::now();
    const PipelineSummary s = pipeline.Run();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = static_cast<double>(s.frames);
    const double fps = n / seconds;
    if (!parallel) single_fps = fps;
    const std::string row = fmt::format("{}{}", parallel ? "two threads" : "one thread", label);
    std::printf("%-44s %7.0f frame pairs/s (%6.0f us each)%s\n", row.c_str(), fps, 1e6 / fps,
                parallel ? fmt::format(", {:.2f}x one thread", fps / single_fps).c_str() : "");
    std::printf(
        "   extraction %.0f us, features %.0f us, search %.0f us, refine %.0f us, filter %.0f us "
        "(per pair; with two threads the camera stages overlap)\n",
        s.stages.extraction_us / n, s.stages.features_us / n, s.stages.search_us / n,
        s.stages.refine_us / n, s.stages.filter_us / n);
  }
}

// The extractors timed, in this order.
const std::array<std::pair<const char*, ExtractionMethod>, 2> kMethods = {
    std::pair{"statistical (default)", ExtractionMethod::kStatistical},
    std::pair{"hsv (the paper's)", ExtractionMethod::kHsv}};

// Extraction alone, microseconds a frame pair per method of kMethods: both
// cameras of every pair, one thread. The methods take turns, a pass over the
// clip each with extractors made afresh, and each keeps its fastest pass:
// what ran just before (another method's buffers, the machine's other work)
// otherwise moves a row by 10-20%.
std::array<double, 2> ExtractionMicros(const std::vector<std::array<cv::Mat, 2>>& frames,
                                       const std::array<BackgroundModel, 2>& background,
                                       int repeat) {
  std::array<double, 2> best_us = {1e300, 1e300};
  for (int r = 0; r < repeat; ++r) {
    for (size_t m = 0; m < kMethods.size(); ++m) {
      ExtractorOptions o;
      o.method = kMethods[m].second;
      std::array<std::unique_ptr<HandExtractor>, 2> extractors{
          HandExtractor::Create(o, background[0]), HandExtractor::Create(o, background[1])};
      cv::Mat mask;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& pair : frames) {
        for (int cam = 0; cam < 2; ++cam) extractors[cam]->Extract(pair[cam], &mask);
      }
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
          static_cast<double>(frames.size());
      best_us[m] = std::min(best_us[m], us);
    }
  }
  return best_us;
}

void PrintExtractionRows(const std::vector<std::array<cv::Mat, 2>>& frames,
                         const std::array<BackgroundModel, 2>& background, int repeat) {
  const std::array<double, 2> best_us = ExtractionMicros(frames, background, repeat);
  for (size_t m = 0; m < kMethods.size(); ++m) {
    std::printf("extraction alone, %-22s %6.0f us per frame pair (fastest of %d passes)\n",
                kMethods[m].first, best_us[m], repeat);
  }
  std::printf("extraction alone, statistical / hsv      %6.2f\n", best_us[0] / best_us[1]);
}

// A clip's frame pairs after its first `background_frames`, decoded into
// memory, and the background as handmatch run takes it by default: the
// streams' first frames.
std::vector<std::array<cv::Mat, 2>> DecodeClip(const std::string& clip, int background_frames,
                                               std::array<BackgroundModel, 2>* background) {
  CameraSourceOptions source_options;
  source_options.background_frames = background_frames;
  CameraStereoSource camera(clip + "/cam0.avi", clip + "/cam1.avi", source_options);
  *background = camera.background();
  std::vector<std::array<cv::Mat, 2>> frames;
  for (StereoFrame f; camera.Next(&f);) {  // not paced: realtime is off
    if (f.usable) frames.push_back({f.images[0].clone(), f.images[1].clone()});
  }
  if (frames.empty()) throw InputError(clip, "no frame pair after the background frames");
  return frames;
}

// --testset: extraction alone on every clip of the set, a row each; then each
// method's mean over the clips and its worst clip.
void PrintTestSetRows(const std::string& testset, int repeat) {
  const std::vector<TestSetClip> clips = ReadTestSetIndex(testset);
  std::printf("extraction alone, us per frame pair (fastest of %d passes), one thread\n", repeat);
  std::printf("%-28s %22s %18s\n", "clip", kMethods[0].first, kMethods[1].first);
  std::array<double, 2> sum{}, worst{};
  std::array<std::string, 2> worst_clip;
  for (const TestSetClip& clip : clips) {
    std::array<BackgroundModel, 2> background;
    const auto frames = DecodeClip(testset + "/" + clip.dir, clip.background_frames, &background);
    const std::array<double, 2> us = ExtractionMicros(frames, background, repeat);
    std::printf("%-28s %22.0f %18.0f\n", clip.dir.c_str(), us[0], us[1]);
    for (size_t m = 0; m < us.size(); ++m) {
      sum[m] += us[m];
      if (us[m] > worst[m]) worst[m] = us[m], worst_clip[m] = clip.dir;
    }
  }
  for (size_t m = 0; m < kMethods.size(); ++m) {
    std::printf("%-22s mean %4.0f us over %zu clips, worst %4.0f us (%s)\n", kMethods[m].first,
                sum[m] / static_cast<double>(clips.size()), clips.size(), worst[m],
                worst_clip[m].c_str());
  }
}

int main(int argc, char** argv) {
  CLI::App app{"bench_pipeline: frames to angles"};
  std::string db_path, clip, testset;
  int repeat = 5;
  CLI::Option* db_option = app.add_option("--db", db_path);
  CLI::Option* clip_option =
      app.add_option("--clip", clip, "folder written by handdb clip")->needs(db_option);
  app.add_option("--testset", testset,
                 "folder written by handdb testset: extraction alone, clip by clip")
      ->excludes(clip_option);
  app.add_option("--repeat", repeat, "passes over the clip")->capture_default_str();
  int refine_repeat = 1;
  app.add_option("--refine-repeat", refine_repeat, "passes with --refine (0: none)")
      ->capture_default_str();
  int background_frames = 10;
  app.add_option("--background", background_frames,
                 "the streams' first frames taken as the background (handdb clip writes 10)")
      ->capture_default_str();
  return cli::RunProgram("bench_pipeline", app, argc, argv, [&] {
    if (clip.empty() && testset.empty()) {
      return cli::ReportFailure("bench_pipeline",
                                "give --clip (and --db) or --testset (see --help)", kExitBadInput);
    }
    cv::setNumThreads(1);
    if (!testset.empty()) {
      PrintTestSetRows(testset, repeat);
      return 0;
    }
    const PoseDatabase db = PoseDatabase::Open(db_path);
    std::array<BackgroundModel, 2> background;
    const std::vector<std::array<cv::Mat, 2>> frames =
        DecodeClip(clip, background_frames, &background);
    std::printf("%zu frame pairs of %dx%d, database %llu entries\n", frames.size(),
                frames[0][0].cols, frames[0][0].rows, static_cast<unsigned long long>(db.size()));
    const HandModel model = LoadDatabaseHand(db.header(), DefaultMeshPath(), db_path);
    const EstimatorOptions defaults;
    PrintPipelineRows(db, frames, background, model, defaults, "", repeat, true);
    EstimatorOptions blend = defaults;
    blend.regression.neighbors = 0;
    PrintPipelineRows(db, frames, background, model, blend, ", no regression (blend)", repeat,
                      false);
    if (refine_repeat > 0) {
      EstimatorOptions refined = defaults;
      refined.refine.enabled = true;
      PrintPipelineRows(db, frames, background, model, refined, ", refined", refine_repeat, true);
    }
    PrintExtractionRows(frames, background, repeat);
    return 0;
  });
}
