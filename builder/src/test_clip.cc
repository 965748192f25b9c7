#include "handpose/builder/test_clip.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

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

// Scripted gestures, as key poses the motion passes through.
const std::vector<std::pair<const char*, const char*>>& Gestures() {
  static const std::vector<std::pair<const char*, const char*>> g = {
      {"open", "index_spread=12,ring_spread=10,little_spread=18"},
      {"grasp",
       "index_mcp_flexion=75,index_pip_flexion=95,middle_mcp_flexion=80,middle_pip_flexion=100,"
       "ring_mcp_flexion=80,ring_pip_flexion=100,little_mcp_flexion=80,little_pip_flexion=100,"
       "thumb_cm_flexion=30,thumb_cm_abduction=30,thumb_opposition=25,thumb_mcp_flexion=40,"
       "thumb_ip_flexion=50"},
      {"pinch",
       "index_mcp_flexion=45,index_pip_flexion=55,thumb_cm_flexion=25,thumb_cm_abduction=35,"
       "thumb_opposition=35,thumb_mcp_flexion=25,thumb_ip_flexion=20,middle_mcp_flexion=20,"
       "middle_pip_flexion=25"},
      {"point",
       "middle_mcp_flexion=85,middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,"
       "little_mcp_flexion=85,little_pip_flexion=100,thumb_cm_flexion=30,thumb_mcp_flexion=40,"
       "thumb_ip_flexion=40"},
      {"two",
       "index_spread=10,middle_spread=-5,ring_mcp_flexion=85,ring_pip_flexion=100,"
       "little_mcp_flexion=85,little_pip_flexion=100,thumb_cm_flexion=30,thumb_mcp_flexion=40,"
       "thumb_ip_flexion=40"},
      {"three",
       "index_spread=10,ring_spread=8,little_mcp_flexion=85,little_pip_flexion=100,"
       "thumb_cm_flexion=35,thumb_mcp_flexion=45,thumb_ip_flexion=45"},
      {"four",
       "index_spread=10,ring_spread=8,little_spread=15,thumb_cm_flexion=40,thumb_mcp_flexion=50"},
      {"letter_y",
       "index_mcp_flexion=85,index_pip_flexion=100,middle_mcp_flexion=85,middle_pip_flexion=100,"
       "ring_mcp_flexion=85,ring_pip_flexion=100,little_spread=25,thumb_cm_abduction=40"},
      {"letter_l",
       "middle_mcp_flexion=85,middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,"
       "little_mcp_flexion=85,little_pip_flexion=100,thumb_cm_abduction=45,thumb_cm_flexion=-15"},
  };
  return g;
}

// The k-th key pose of a clip: natural motion mixes a gesture in every third key
// (each keeping the wrist and forearm of the natural pose there); uniform draws
// every DOF independently.
HandPose KeyPose(Motion motion, uint64_t seed, int k) {
  if (motion == Motion::kUniform) return SampleUniformPose(seed, k);
  HandPose p = SampleNaturalPose(seed, k);
  if (k % 3 == 2) {
    const auto& g = Gestures()[(k / 3) % Gestures().size()];
    HandPose gesture = HandPose::Parse(g.second, g.first);
    for (int d = kNumFingerDofs; d < kNumDofs; ++d) gesture.deg[d] = p.deg[d];
    p = gesture;
  }
  return p;
}

// A camera moved as `conditions` says, deterministically from the seed.
PinholeCamera Perturbed(const PinholeCamera& nominal, const ClipConditions& c, uint64_t seed,
                        int cam) {
  if (c.orbit_deg == 0 && c.distance_spread == 0 && c.roll_deg == 0) return nominal;
  cv::RNG rng(seed * 104729 + cam * 31 + 17);
  const double kDeg = 3.14159265358979323846 / 180.0;
  const double azimuth = rng.uniform(-c.orbit_deg, c.orbit_deg) * kDeg;
  const double elevation = rng.uniform(-c.orbit_deg, c.orbit_deg) * kDeg;
  const double scale = 1.0 + rng.uniform(-c.distance_spread, c.distance_spread);
  const double roll = rng.uniform(-c.roll_deg, c.roll_deg) * kDeg;
  // The camera's position relative to the point it looks at, moved round it.
  const Eigen::Isometry3d hand_from_camera = nominal.camera_from_hand.inverse();
  const Eigen::Vector3d position = hand_from_camera.translation();
  const Eigen::Vector3d forward = hand_from_camera.linear().col(2);
  const Eigen::Vector3d target = position + forward * position.norm();  // ~ the look-at point
  const Eigen::Vector3d up(0, 1, 0);
  Eigen::Vector3d offset = position - target;
  offset = Eigen::AngleAxisd(azimuth, up) * offset;
  const Eigen::Vector3d side = offset.cross(up).normalized();
  offset = Eigen::AngleAxisd(elevation, side) * offset;
  PinholeCamera out = nominal;
  out.camera_from_hand = PinholeCamera::LookAt(target + scale * offset, target, up);
  // Roll about the optical axis.
  out.camera_from_hand =
      Eigen::Isometry3d(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ())) * out.camera_from_hand;
  return out;
}

void AddClutter(cv::Mat* bg, uint64_t seed, int cam) {
  cv::RNG rng(seed * 15485863 + cam);
  for (int i = 0; i < 14; ++i) {
    const cv::Scalar colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    const cv::Point a(rng.uniform(0, bg->cols), rng.uniform(0, bg->rows));
    if (i % 2 == 0) {
      cv::rectangle(*bg, a, a + cv::Point(rng.uniform(8, 60), rng.uniform(8, 60)), colour,
                    cv::FILLED);
    } else {
      cv::line(*bg, a, cv::Point(rng.uniform(0, bg->cols), rng.uniform(0, bg->rows)), colour,
               rng.uniform(1, 5), cv::LINE_AA);
    }
  }
}

// A scripted clip's key pose: the named gesture, or nullopt when the hand is away.
std::optional<HandPose> ScriptPose(const std::vector<std::string>& script, int k) {
  const std::string& name = script[std::min<size_t>(k, script.size() - 1)];
  if (name == "away") return std::nullopt;
  for (const auto& [gesture, pose] : Gestures()) {
    if (name == gesture) return HandPose::Parse(pose, gesture);
  }
  HANDPOSE_CHECK(false);  // ClipOptions::Check() rejects unknown names
  return std::nullopt;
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
  const ClipConditions& c = conditions;
  if (c.orbit_deg < 0 || c.orbit_deg > 45 || c.distance_spread < 0 || c.distance_spread > 0.5 ||
      c.roll_deg < 0 || c.roll_deg > 90 || c.noise_sigma < 0 ||
      !(c.brightness > 0.2 && c.brightness < 3)) {
    throw InputError("clip conditions",
                     "out of range (orbit <= 45, distance <= 0.5, roll <= 90, "
                     "noise >= 0, brightness in (0.2, 3))");
  }
  shape.Check();
  for (const std::string& name : script) {
    bool known = name == "away";
    for (const auto& g : Gestures()) known = known || name == g.first;
    if (!known) throw InputError("--script", fmt::format("unknown gesture '{}'", name));
  }
}

void WriteTestClip(const ClipOptions& o) {
  o.Check();
  const HandModel model = HandModel::Load(o.mesh_path, o.shape);
  CameraRig rig = CameraRig::Load(o.rig_path);
  for (int cam = 0; cam < 2; ++cam)
    rig.cameras[cam] = Perturbed(rig.cameras[cam], o.conditions, o.seed, cam);
  const cv::Size size(rig.cameras[0].width, rig.cameras[0].height);
  cv::RNG noise_rng(o.seed * 7 + 3);
  const auto add_noise = [&](cv::Mat* frame) {
    if (o.conditions.noise_sigma <= 0) return;
    cv::Mat noise(frame->size(), CV_16SC3);
    noise_rng.fill(noise, cv::RNG::NORMAL, 0, o.conditions.noise_sigma);
    cv::Mat wide;
    frame->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*frame, CV_8UC3);
  };
  OffscreenRenderer renderer(size.width, size.height);
  std::array<cv::Mat, 2> backgrounds;
  std::array<cv::VideoWriter, 2> videos;
  for (int cam = 0; cam < 2; ++cam) {
    backgrounds[cam] = MakeBackground(size, o.seed, cam);
    if (o.conditions.clutter) AddClutter(&backgrounds[cam], o.seed, cam);
    WriteImage(fmt::format("{}/background{}.png", o.out_dir, cam), backgrounds[cam]);
    const std::string path = fmt::format("{}/cam{}.avi", o.out_dir, cam);
    videos[cam].open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), o.fps,
                     size);
    if (!videos[cam].isOpened()) throw InputError(path, "cannot write an MJPG video");
    videos[cam].set(cv::VIDEOWRITER_PROP_QUALITY, 95);
    for (int i = 0; i < o.background_frames; ++i) {
      cv::Mat frame = backgrounds[cam].clone();
      add_noise(&frame);
      videos[cam].write(frame);
    }
  }
  std::ofstream truth(o.out_dir + "/ground_truth.jsonl");
  if (!truth) throw InputError(o.out_dir + "/ground_truth.jsonl", "cannot write");
  PosedMesh mesh;
  cv::Mat shaded, mask, frame;
  HandPose from = KeyPose(o.motion, o.seed, 0), to = KeyPose(o.motion, o.seed, 1);
  for (int f = 0; f < o.frames; ++f) {
    const int segment = f / o.frames_per_pose;
    if (f % o.frames_per_pose == 0 && f > 0) {
      from = to;
      to = KeyPose(o.motion, o.seed, segment + 1);
    }
    HandPose pose =
        Interpolate(from, to, static_cast<double>(f % o.frames_per_pose) / o.frames_per_pose);
    bool away = false;
    if (!o.script.empty()) {
      // Scripted: move from the previous gesture to this one over the first
      // half of its frames, then hold it.
      const auto here = ScriptPose(o.script, segment);
      const auto before = segment > 0 ? ScriptPose(o.script, segment - 1) : here;
      away = !here.has_value();
      if (here) {
        const double t = std::min(1.0, 2.0 * (f % o.frames_per_pose) / o.frames_per_pose);
        pose = Interpolate(before ? *before : *here, *here, t);
      }
    }
    if (away) {
      for (int cam = 0; cam < 2; ++cam) {
        backgrounds[cam].convertTo(frame, -1, o.conditions.brightness);
        add_noise(&frame);
        videos[cam].write(frame);
      }
      nlohmann::ordered_json j;
      j["frame"] = o.background_frames + f;
      j["time"] = (o.background_frames + f) / o.fps;
      j["hand"] = false;
      truth << j.dump() << "\n";
      continue;
    }
    model.Pose(pose, o.hand, &mesh);
    for (int cam = 0; cam < 2; ++cam) {
      renderer.RenderShaded(mesh, rig.cameras[cam], ShadingOptions{}, &shaded);
      renderer.RenderMask(mesh, rig.cameras[cam], &mask);
      // The lighting changed since the background was recorded: the whole frame,
      // background and hand, is brighter or darker.
      backgrounds[cam].convertTo(frame, -1, o.conditions.brightness);
      if (o.conditions.brightness != 1.0) shaded.convertTo(shaded, -1, o.conditions.brightness);
      shaded.copyTo(frame, mask);
      add_noise(&frame);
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
  meta["motion"] = o.motion == Motion::kNatural ? "natural (with scripted gestures)" : "uniform";
  if (!o.script.empty()) meta["script"] = o.script;
  meta["frames_per_pose"] = o.frames_per_pose;
  meta["conditions"] = {
      {"orbit_deg", o.conditions.orbit_deg},   {"distance_spread", o.conditions.distance_spread},
      {"roll_deg", o.conditions.roll_deg},     {"noise_sigma", o.conditions.noise_sigma},
      {"brightness", o.conditions.brightness}, {"clutter", o.conditions.clutter}};
  meta["hand"] = HandednessName(o.hand);
  meta["hand_shape"] = nlohmann::json::parse(o.shape.ToJson());
  meta["rig"] = rig.ToYaml();  // as recorded, perturbations included
  std::ofstream(o.out_dir + "/clip.json") << meta.dump(2) << "\n";
}

}  // namespace handpose
