// The refinement's speed against its accuracy: handmatch eval's pipeline (one
// thread) over a test set, the lookup alone and then the fit at each of a few
// render scales and sweeps, each with the headline set's finger MAE (synergy:
// natural motion out of the database's prior) and frame pairs per second. A
// row each, and a PNG of the trade-off with the targets (5 degrees,
// 60 frame pairs/s on one thread).
// A small test set (the test seed, 2, by default) keeps it to a minute or two:
//   build/bin/handdb testset --out TS --sets synergy --frames 20 --conditions nominal clutter
//   build/bin/bench_refine --db DB.h5 --testset TS --png refine_tradeoff.png
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/imgcodecs.hpp>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <vector>

#include "handpose/core/cli_main.h"
#include "handpose/core/error.h"
#include "handpose/eval/evaluation.h"
#include "handpose/eval/plots.h"

using namespace handpose;

namespace {

struct Setting {
  bool refine = false;
  double scale = 1;
  int sweeps = RefineOptions{}.sweeps;
  std::vector<double> steps_deg = RefineOptions{}.steps_deg;
  double finger_search_deg = RefineOptions{}.finger_search_deg;
  std::string Label() const {
    return refine ? fmt::format("scale {:g}, steps {}, sweeps {}, search {:g}", scale,
                                fmt::join(steps_deg, "/"), sweeps, finger_search_deg)
                  : "lookup alone";
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the refinement's speed against its accuracy"};
  std::string db_path, testset, png = "refine_tradeoff.png";
  app.add_option("--db", db_path, "pose database")->required();
  app.add_option("--testset", testset, "folder written by handdb testset")->required();
  app.add_option("--png", png, "the trade-off's picture");
  return cli::RunProgram("bench_refine", app, argc, argv, [&] {
    const PoseDatabase db = PoseDatabase::Open(db_path);
    // From the cheapest fit to the default (the last).
    const std::vector<double> steps = RefineOptions{}.steps_deg;
    const std::vector<Setting> settings{{false},           {true, 0.5, 1}, {true, 0.5, 2},
                                        {true, 1, 2, {3}}, {true, 1, 1},   {true, 1, 2, steps, 0},
                                        {true, 1, 4},      {true, 1, 2}};
    std::vector<LabelledPoint> points;
    std::printf("%-44s %10s %12s %12s %12s\n", "setting", "finger MAE", "pairs/s", "paper MAE",
                "oracle MAE");
    for (const Setting& s : settings) {
      EstimatorOptions o;
      o.refine.enabled = s.refine;
      o.refine.scale = s.scale;
      o.refine.sweeps = s.sweeps;
      o.refine.steps_deg = s.steps_deg;
      o.refine.finger_search_deg = s.finger_search_deg;
      const Evaluation ev = Evaluate(db, db_path, testset, o, {false, false});
      const ClipEvaluation* headline = Headline(ev);
      if (headline == nullptr) {
        throw InputError(testset, "has neither a synergy nor a natural set to measure on");
      }
      const double mae = headline->ours.FingerMae();
      std::printf("%-44s %10.2f %12.1f %12.2f %12.2f\n", s.Label().c_str(), mae, ev.fps(),
                  headline->paper.FingerMae(), headline->oracle.FingerMae());
      std::fflush(stdout);
      points.push_back({s.Label(), ev.fps(), mae});
    }
    const cv::Mat plot =
        TradeOffPlot("the fit: finger MAE (headline set) against speed, one thread",
                     "frame pairs/s (log)", "finger MAE, degrees", points, 60, 5);
    if (!cv::imwrite(png, plot)) throw InputError(png, "cannot be written");
    std::printf("wrote %s\n", png.c_str());
    return 0;
  });
}
