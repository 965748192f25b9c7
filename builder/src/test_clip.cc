#include "handpose/builder/test_clip.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "handpose/builder/natural_pose_prior.h"
#include "handpose/builder/offscreen_renderer.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {
namespace {

// A smooth background: a colour gradient with soft blobs, different per camera.
cv::Mat MakeBackground(cv::Size size, uint64_t seed, int cam) {
  cv::RNG rng(seed * 7919 + cam);
  cv::Mat bg(size, CV_8UC3);
  const cv::Vec3f a(rng.uniform(40, 120), rng.uniform(60, 140), rng.uniform(40, 100));
  const cv::Vec3f b(rng.uniform(80, 200), rng.uniform(60, 160), rng.uniform(40, 120));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float t =
          0.5f * (static_cast<float>(x) / size.width + static_cast<float>(y) / size.height);
      const cv::Vec3f c = a * (1 - t) + b * t;
      bg.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]),
                    cv::saturate_cast<uint8_t>(c[2]));
    }
  }
  for (int i = 0; i < 6; ++i) {
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar colour(rng.uniform(30, 200), rng.uniform(30, 200), rng.uniform(30, 120));
    cv::circle(bg, centre, rng.uniform(10, 40), colour, cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(bg, bg, {5, 5}, 0);
  return bg;
}

HandPose Interpolate(const HandPose& a, const HandPose& b, double t) {
  const double s = 0.5 - 0.5 * std::cos(3.14159265358979323846 * t);  // eased
  HandPose p;
  for (int d = 0; d < kNumDofs; ++d) p.deg[d] = a.deg[d] + s * (b.deg[d] - a.deg[d]);
  return p;
}

}  // namespace

void ClipOptions::Check() const {
  namespace fs = std::filesystem;
  if (out_dir.empty() || !fs::is_directory(out_dir)) {
    throw InputError(out_dir.empty() ? "--out" : out_dir, "the output folder does not exist");
  }
  if (frames < 1 || background_frames < 0 || frames_per_pose < 1 || !(fps > 0)) {
    throw InputError("clip", "frames and frames per pose must be positive, fps too");
  }
  shape.Check();
}

void WriteTestClip(const ClipOptions& o) {
  o.Check();
  const HandModel model = HandModel::Load(o.mesh_path, o.shape);
  const CameraRig rig = CameraRig::Load(o.rig_path);
  const cv::Size size(rig.cameras[0].width, rig.cameras[0].height);
  OffscreenRenderer renderer(size.width, size.height);
  std::array<cv::Mat, 2> backgrounds;
  std::array<cv::VideoWriter, 2> videos;
  for (int cam = 0; cam < 2; ++cam) {
    backgrounds[cam] = MakeBackground(size, o.seed, cam);
    WriteImage(fmt::format("{}/background{}.png", o.out_dir, cam), backgrounds[cam]);
    const std::string path = fmt::format("{}/cam{}.avi", o.out_dir, cam);
    videos[cam].open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), o.fps,
                     size);
    if (!videos[cam].isOpened()) throw InputError(path, "cannot write an MJPG video");
    videos[cam].set(cv::VIDEOWRITER_PROP_QUALITY, 95);
    for (int i = 0; i < o.background_frames; ++i) videos[cam].write(backgrounds[cam]);
  }
  std::ofstream truth(o.out_dir + "/ground_truth.jsonl");
  if (!truth) throw InputError(o.out_dir + "/ground_truth.jsonl", "cannot write");
  PosedMesh mesh;
  cv::Mat shaded, mask, frame;
  HandPose from = SampleNaturalPose(o.seed, 0), to = SampleNaturalPose(o.seed, 1);
  for (int f = 0; f < o.frames; ++f) {
    const int segment = f / o.frames_per_pose;
    if (f % o.frames_per_pose == 0 && f > 0) {
      from = to;
      to = SampleNaturalPose(o.seed, segment + 1);
    }
    const HandPose pose =
        Interpolate(from, to, static_cast<double>(f % o.frames_per_pose) / o.frames_per_pose);
    model.Pose(pose, o.hand, &mesh);
    for (int cam = 0; cam < 2; ++cam) {
      renderer.RenderShaded(mesh, rig.cameras[cam], ShadingOptions{}, &shaded);
      renderer.RenderMask(mesh, rig.cameras[cam], &mask);
      frame = backgrounds[cam].clone();
      shaded.copyTo(frame, mask);
      videos[cam].write(frame);
    }
    nlohmann::ordered_json j;
    j["frame"] = o.background_frames + f;
    j["time"] = (o.background_frames + f) / o.fps;
    nlohmann::ordered_json angles, joints;
    for (int d = 0; d < kNumDofs; ++d) angles[DofTable()[d].name] = pose.deg[d];
    const auto positions = model.JointPositions(pose, o.hand);
    for (int k = 0; k < kNumMeshJoints; ++k) {
      joints[MeshJointNames()[k]] = {positions[k].x(), positions[k].y(), positions[k].z()};
    }
    j["angles"] = angles;
    j["joints"] = joints;
    truth << j.dump() << "\n";
  }
  nlohmann::ordered_json meta;
  meta["seed"] = o.seed;
  meta["frames"] = o.frames;
  meta["background_frames"] = o.background_frames;
  meta["fps"] = o.fps;
  meta["motion"] = fmt::format("natural poses (seed {}), a new one every {} frames, eased", o.seed,
                               o.frames_per_pose);
  meta["hand"] = HandednessName(o.hand);
  meta["hand_shape"] = nlohmann::json::parse(o.shape.ToJson());
  meta["rig"] = rig.ToYaml();
  std::ofstream(o.out_dir + "/clip.json") << meta.dump(2) << "\n";
}

}  // namespace handpose
