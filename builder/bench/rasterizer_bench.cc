// The core's CPU silhouette rasterizer (what a fit renders many times a frame)
// against the builder's OSMesa silhouettes, in the same run: time per
// silhouette at the camera's size and at half size, and their agreement.
//   build/bin/bench_rasterizer [--poses 200]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include <opencv2/core.hpp>

#include "handpose/builder/natural_pose_prior.h"
#include "handpose/builder/offscreen_renderer.h"
#include "handpose/core/cli_main.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/render/silhouette_rasterizer.h"

using namespace handpose;

namespace {

double IoU(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  return static_cast<double>(cv::countNonZero(both)) / std::max(1, cv::countNonZero(either));
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_rasterizer: CPU silhouettes against OSMesa"};
  int poses = 200;
  app.add_option("--poses", poses, "natural poses drawn (seed 5)")->capture_default_str();
  return cli::RunProgram("bench_rasterizer", app, argc, argv, [&] {
    const HandModel model = HandModel::Load(DefaultMeshPath());
    const CameraRig rig = CameraRig::Load(DefaultRigPath());
    OffscreenRenderer osmesa(rig.cameras[0].width, rig.cameras[0].height);
    SilhouetteRasterizer cpu;
    PosedMesh mesh;
    cv::Mat reference, ours, half;
    double worst = 1, mean = 0, t_osmesa = 0, t_cpu = 0, t_half = 0, t_pose = 0;
    int n = 0;
    for (int i = 0; i < poses; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      model.Pose(SampleNaturalPose(5, i), Handedness::kRight, &mesh);
      t_pose += Seconds(t0);
      for (const PinholeCamera& camera : rig.cameras) {
        t0 = std::chrono::steady_clock::now();
        osmesa.RenderMask(mesh, camera, &reference);
        t_osmesa += Seconds(t0);
        t0 = std::chrono::steady_clock::now();
        cpu.Render(mesh, camera, &ours);
        t_cpu += Seconds(t0);
        const PinholeCamera small = Scaled(camera, 0.5);
        t0 = std::chrono::steady_clock::now();
        cpu.Render(mesh, small, &half);
        t_half += Seconds(t0);
        const double iou = IoU(reference, ours);
        worst = std::min(worst, iou);
        mean += iou;
        ++n;
      }
    }
    std::printf("%d silhouettes of %dx%d, %zu triangles\n", n, rig.cameras[0].width,
                rig.cameras[0].height, mesh.indices.size() / 3);
    std::printf("OSMesa                 %6.0f us per silhouette\n", 1e6 * t_osmesa / n);
    std::printf(
        "CPU rasterizer         %6.0f us per silhouette (IoU with OSMesa: mean %.4f, "
        "worst %.4f)\n",
        1e6 * t_cpu / n, mean / n, worst);
    std::printf("CPU rasterizer, half   %6.0f us per silhouette\n", 1e6 * t_half / n);
    std::printf("posing the mesh        %6.0f us per pose\n", 1e6 * t_pose / poses);
    return 0;
  });
}
