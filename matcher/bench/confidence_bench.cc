// Calibrates "no hand": the estimator on frames of a hand and on the garbage a
// failed camera or a changing scene gives (a lens cap, glare, noise, random
// blobs, a person's head and shoulders, a lighting change, hand-free frames),
// each to one camera and to both. Prints, per kind of frame, how often the
// plausibility gates refuse it and why, and the confidence of what passes, so
// that the default minimum confidence can sit between good and garbage.
//   build/bin/handdb testset --out TS --seed 1      (the tuning seed)
//   build/bin/bench_confidence --db DB.h5 --testset TS
#include <opencv2/imgproc.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <vector>

#include "handpose/core/cli_main.h"
#include "handpose/core/error.h"
#include "handpose/eval/test_set_index.h"
#include "handpose/matcher/frame_source.h"
#include "handpose/matcher/pose_estimator.h"

using namespace handpose;

namespace {

using Pair = std::array<cv::Mat, 2>;

struct Kind {
  int frames = 0, hand = 0;
  std::map<std::string, int> refused;  // why, when refused before the search
  std::vector<float> confidence;       // of the frames that reached the search
  std::vector<float> area_ratio;       // query hand area / the best entry's
  std::vector<float> brightness;       // frame over background brightness, both cameras
};

cv::Mat Blobs(const cv::Mat& bg, cv::RNG& rng) {
  cv::Mat out = bg.clone();
  const int n = rng.uniform(1, 4);
  for (int i = 0; i < n; ++i) {
    const cv::Point c(rng.uniform(0, out.cols), rng.uniform(0, out.rows));
    const cv::Size axes(rng.uniform(10, out.cols / 3), rng.uniform(10, out.rows / 2));
    const cv::Scalar colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    cv::ellipse(out, c, axes, rng.uniform(0, 180), 0, 360, colour, cv::FILLED);
  }
  return out;
}

// A person behind the operator: a skin-coloured head on a neck and shoulders
// rising from the bottom border.
cv::Mat Person(const cv::Mat& bg, cv::RNG& rng) {
  cv::Mat out = bg.clone();
  const int x = rng.uniform(out.cols / 4, 3 * out.cols / 4);
  const int head = rng.uniform(out.rows / 8, out.rows / 5);
  const int y = rng.uniform(out.rows / 4, out.rows / 2);
  const cv::Scalar skin(rng.uniform(60, 140), rng.uniform(100, 170), rng.uniform(150, 230));
  const cv::Scalar shirt(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
  cv::rectangle(out, {x - 3 * head, y + 2 * head}, {x + 3 * head, out.rows}, shirt, cv::FILLED);
  cv::rectangle(out, {x - head / 3, y}, {x + head / 3, y + 2 * head}, skin, cv::FILLED);
  cv::ellipse(out, {x, y}, {head * 3 / 4, head}, 0, 0, 360, skin, cv::FILLED);
  return out;
}

cv::Mat Noise(cv::Size size, cv::RNG& rng) {
  cv::Mat out(size, CV_8UC3);
  rng.fill(out, cv::RNG::UNIFORM, 0, 256);
  return out;
}

void Quantiles(const std::vector<float>& v, const char* label) {
  if (v.empty()) {
    std::printf("      %-11s -\n", label);
    return;
  }
  std::vector<float> s = v;
  std::sort(s.begin(), s.end());
  const auto q = [&](double p) { return s[static_cast<size_t>(p * (s.size() - 1))]; };
  std::printf("      %-11s min %.3f  p5 %.3f  p50 %.3f  p95 %.3f  max %.3f\n", label, s.front(),
              q(0.05), q(0.5), q(0.95), s.back());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_confidence: good frames against garbage"};
  std::string db_path, testset;
  int max_clips = 1000;
  app.add_option("--db", db_path)->required();
  app.add_option("--testset", testset, "folder written by handdb testset (tuning seed)")
      ->required();
  app.add_option("--clips", max_clips, "use at most this many clips")->capture_default_str();
  return cli::RunProgram("bench_confidence", app, argc, argv, [&] {
    const PoseDatabase db = PoseDatabase::Open(db_path);
    const std::vector<TestSetClip> index = ReadTestSetIndex(testset);
    EstimatorOptions options;
    const double threshold = options.min_confidence;
    options.min_confidence = 0;  // see every confidence; the threshold is applied below
    options.filter.enabled = false;
    std::map<std::string, Kind> kinds;
    cv::RNG rng(12345);
    int clips = 0;
    for (const TestSetClip& c : index) {
      if (clips++ >= max_clips) break;
      const std::string dir = testset + "/" + c.dir;
      const int k = c.background_frames;
      FrameSource s0(dir + "/cam0.avi"), s1(dir + "/cam1.avi");
      std::vector<Pair> frames;
      Pair p;
      while (s0.Read(&p[0]) && s1.Read(&p[1])) frames.push_back({p[0].clone(), p[1].clone()});
      std::array<BackgroundModel, 2> bg;
      for (int i = 0; i < k; ++i) bg[0].Add(frames[i][0]), bg[1].Add(frames[i][1]);
      PoseEstimator estimator(db, options);
      estimator.SetBackground(bg);
      const auto run = [&](const std::string& kind, const Pair& pair) {
        Kind& r = kinds[kind];
        const Estimate e = estimator.FromFrames(pair, 0);
        ++r.frames;
        r.brightness.push_back(e.brightness_ratio[0]);
        r.brightness.push_back(e.brightness_ratio[1]);
        if (e.outcome == Outcome::kHand) {
          r.confidence.push_back(e.confidence);
          r.area_ratio.push_back(e.area_ratio);
          r.hand += e.confidence >= threshold;
        } else {
          ++r.refused[e.note.substr(0, 70)];
        }
      };
      const cv::Size size = frames[0][0].size();
      const cv::Mat black = cv::Mat::zeros(size, CV_8UC3);
      const cv::Mat white(size, CV_8UC3, cv::Scalar::all(255));
      for (int i = 0; i < k; ++i) run("hand-free frames", frames[i]);
      for (size_t i = k; i < frames.size(); ++i) {
        const Pair& f = frames[i];
        const int cam = static_cast<int>(i % 2);  // which camera fails
        const auto one = [&](const cv::Mat& bad) {
          Pair out = f;
          out[cam] = bad;
          return out;
        };
        run("good (" + (c.condition.empty() ? std::string("?") : c.condition) + ")", f);
        run("lens cap, one camera", one(black));
        run("lens cap, both", {black, black});
        run("glare, one camera", one(white));
        run("glare, both", {white, white});
        run("noise, one camera", one(Noise(size, rng)));
        run("noise, both", {Noise(size, rng), Noise(size, rng)});
        run("random blobs, both", {Blobs(frames[0][0], rng), Blobs(frames[0][1], rng)});
        run("person behind, both", {Person(frames[0][0], rng), Person(frames[0][1], rng)});
        Pair dark, bright;
        for (int j = 0; j < 2; ++j) {
          f[j].convertTo(dark[j], -1, 0.5);
          f[j].convertTo(bright[j], -1, 1.7);
        }
        run("lighting x0.5 (hand in view)", dark);
        run("lighting x1.7 (hand in view)", bright);
      }
    }
    std::printf(
        "database %s (%llu entries), test set %s, %d clips; default minimum confidence "
        "%.2f\n\n",
        db_path.c_str(), static_cast<unsigned long long>(db.size()), testset.c_str(),
        std::min<int>(clips, max_clips), threshold);
    for (const auto& [name, r] : kinds) {
      std::printf("%-30s %5d frames, %5.1f%% taken as a hand\n", name.c_str(), r.frames,
                  100.0 * r.hand / std::max(1, r.frames));
      for (const auto& [why, n] : r.refused) {
        std::printf("      refused %5.1f%%: %s\n", 100.0 * n / r.frames, why.c_str());
      }
      Quantiles(r.confidence, "confidence");
      Quantiles(r.area_ratio, "area ratio");
      Quantiles(r.brightness, "brightness");
      for (const double t : {0.1, 0.15, 0.2, 0.25, 0.3}) {
        const auto above = std::count_if(r.confidence.begin(), r.confidence.end(),
                                         [&](float x) { return x >= t; });
        std::printf("      at minimum %.2f: %5.1f%% a hand\n", t,
                    100.0 * above / std::max(1, r.frames));
      }
    }
    return 0;
  });
}
