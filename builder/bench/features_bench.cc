// Time of the feature step on rendered 320x240 hand masks, single thread.
//   build/bin/bench_features [--benchmark_repetitions=5]
// The masks are rendered once (uniform random poses, both cameras of the default
// rig); each benchmark iteration extracts the features of one of them in turn.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <random>
#include <vector>

#include "handpose/builder/offscreen_renderer.h"
#include "handpose/core/default_paths.h"
#include "handpose/features/chamfer_distance.h"
#include "handpose/features/feature_extractor.h"
#include "handpose/features/hand_region.h"
#include "handpose/features/reference_point.h"

namespace handpose {
namespace {

const std::vector<cv::Mat>& Masks() {
  static const std::vector<cv::Mat> masks = [] {
    cv::setNumThreads(1);
    const HandModel model = HandModel::Load(DefaultMeshPath());
    const CameraRig rig = CameraRig::Load(DefaultRigPath());
    OffscreenRenderer renderer(rig.cameras[0].width, rig.cameras[0].height);
    std::mt19937 rng(3);
    std::vector<cv::Mat> out;
    PosedMesh mesh;
    for (int i = 0; i < 200; ++i) {
      HandPose pose;
      for (int d = 0; d < kNumDofs; ++d) {
        pose.deg[d] = std::uniform_real_distribution<double>(DofTable()[d].min_deg,
                                                             DofTable()[d].max_deg)(rng);
      }
      model.Pose(pose, Handedness::kRight, &mesh);
      for (const PinholeCamera& camera : rig.cameras) {
        cv::Mat mask;
        renderer.RenderMask(mesh, camera, &mask);
        out.push_back(mask.clone());
      }
    }
    return out;
  }();
  return masks;
}

void BM_FeatureStep(benchmark::State& state) {
  const auto& masks = Masks();
  const FeatureExtractor extractor;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(extractor.Extract(masks[i++ % masks.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FeatureStep)->Unit(benchmark::kMicrosecond);

// The stages alone, to see where the time goes.
void BM_LargestComponent(benchmark::State& state) {
  const auto& masks = Masks();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(LargestComponent(masks[i++ % masks.size()]));
}
BENCHMARK(BM_LargestComponent)->Unit(benchmark::kMicrosecond);

void BM_ForearmInclination(benchmark::State& state) {
  std::vector<HandRegion> regions;
  for (const cv::Mat& m : Masks()) regions.push_back(LargestComponent(m));
  const ForearmOptions options;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(EstimateForearmInclination(regions[i++ % regions.size()], options));
  }
}
BENCHMARK(BM_ForearmInclination)->Unit(benchmark::kMicrosecond);

void BM_ReferencePoint(benchmark::State& state) {
  std::vector<HandRegion> regions;
  for (const cv::Mat& m : Masks()) regions.push_back(LargestComponent(m));
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(FindReferencePoint(regions[i++ % regions.size()].mask));
}
BENCHMARK(BM_ReferencePoint)->Unit(benchmark::kMicrosecond);

// The reference point's distance transform, ours beside OpenCV's (the same bits).
void BM_ChamferDistance(benchmark::State& state) {
  std::vector<HandRegion> regions;
  for (const cv::Mat& m : Masks()) regions.push_back(LargestComponent(m));
  ChamferDistance chamfer;
  cv::Mat distance;
  size_t i = 0;
  for (auto _ : state) chamfer.Compute(regions[i++ % regions.size()].mask, &distance);
}
BENCHMARK(BM_ChamferDistance)->Unit(benchmark::kMicrosecond);

void BM_OpenCvDistanceTransform(benchmark::State& state) {
  std::vector<HandRegion> regions;
  for (const cv::Mat& m : Masks()) regions.push_back(LargestComponent(m));
  cv::Mat distance;
  size_t i = 0;
  for (auto _ : state) {
    cv::distanceTransform(regions[i++ % regions.size()].mask, distance, cv::DIST_L2,
                          cv::DIST_MASK_5, CV_32F);
  }
}
BENCHMARK(BM_OpenCvDistanceTransform)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
