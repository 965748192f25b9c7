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

// Scripted camera failures: the operator's hand holds its last gesture while
// one camera (or the scene's lighting) fails.
struct CameraFailure {
  const char* name;
  int camera;     // -1: both (the lighting of the scene)
  double gain;    // the frame times this (0: black; a lens cap)
  bool noise;     // uniform noise instead of an image
  bool saturate;  // a white frame (glare)
};
const std::vector<CameraFailure>& CameraFailures() {
  static const std::vector<CameraFailure> f = {
      {"cap0", 0, 0, false, false},   {"cap1", 1, 0, false, false},
      {"glare0", 0, 1, false, true},  {"glare1", 1, 1, false, true},
      {"noise0", 0, 1, true, false},  {"noise1", 1, 1, true, false},
      {"dim", -1, 0.5, false, false}, {"bright", -1, 1.7, false, false},
  };
  return f;
}
const CameraFailure* FindFailure(const std::string& name) {
  for (const CameraFailure& f : CameraFailures()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

// A scripted clip's key pose: the named gesture; the last gesture before it for
// a camera failure; nullopt when the hand is away.
std::optional<HandPose> ScriptPose(const std::vector<std::string>& script, int k) {
  for (int i = std::min<int>(k, static_cast<int>(script.size()) - 1); i >= 0; --i) {
    const std::string& name = script[i];
    if (name == "away") return std::nullopt;
    if (FindFailure(name) != nullptr) continue;
    for (const auto& [gesture, pose] : Gestures()) {
      if (name == gesture) return HandPose::Parse(pose, gesture);
    }
    HANDPOSE_CHECK(false);  // ClipOptions::Check() rejects unknown names
  }
  return HandPose::Parse(Gestures().front().second, "open");  // a failure first: an open hand
}

const CameraFailure* ScriptFailure(const std::vector<std::string>& script, int k) {
  return FindFailure(script[std::min<size_t>(k, script.size() - 1)]);
}

void ApplyFailure(const CameraFailure& f, int cam, cv::RNG* rng, cv::Mat* frame) {
  if (f.camera >= 0 && f.camera != cam) return;
  if (f.noise) {
    rng->fill(*frame, cv::RNG::UNIFORM, 0, 256);
  } else if (f.saturate) {
    frame->setTo(cv::Scalar::all(255));
  } else {
    frame->convertTo(*frame, -1, f.gain);
  }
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
    bool known = name == "away" || FindFailure(name) != nullptr;
    for (const auto& g : Gestures()) known = known || name == g.first;
    if (!known) throw InputError("--script", fmt::format("unknown gesture '{}'", name));
  }
}

namespace {

// The clip being written: the scene, the two videos and the ground truth.
class ClipWriter {
 public:
  explicit ClipWriter(const ClipOptions& o)
      : o_(o),
        model_(HandModel::Load(o.mesh_path, o.shape)),
        rig_(CameraRig::Load(o.rig_path)),
        size_(rig_.cameras[0].width, rig_.cameras[0].height),
        renderer_(size_.width, size_.height),
        noise_rng_(o.seed * 7 + 3) {
    for (int cam = 0; cam < 2; ++cam) {
      rig_.cameras[cam] = Perturbed(rig_.cameras[cam], o.conditions, o.seed, cam);
      backgrounds_[cam] = MakeBackground(size_, o.seed, cam);
      if (o.conditions.clutter) AddClutter(&backgrounds_[cam], o.seed, cam);
      WriteImage(fmt::format("{}/background{}.png", o.out_dir, cam), backgrounds_[cam]);
      const std::string path = fmt::format("{}/cam{}.avi", o.out_dir, cam);
      videos_[cam].open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), o.fps,
                        size_);
      if (!videos_[cam].isOpened()) throw InputError(path, "cannot write an MJPG video");
      videos_[cam].set(cv::VIDEOWRITER_PROP_QUALITY, 95);
      // The hand-free frames first.
      for (int i = 0; i < o.background_frames; ++i) {
        cv::Mat frame = backgrounds_[cam].clone();
        AddNoise(&frame);
        videos_[cam].write(frame);
      }
    }
    truth_.open(o.out_dir + "/ground_truth.jsonl");
    if (!truth_) throw InputError(o.out_dir + "/ground_truth.jsonl", "cannot write");
  }

  const CameraRig& rig() const { return rig_; }

  // Frame f of the motion: the hand at `pose`, or none; a camera failure or not.
  void HandFrame(int f, const std::optional<HandPose>& pose, const CameraFailure* failure) {
    if (pose) model_.Pose(*pose, o_.hand, &mesh_);
    for (int cam = 0; cam < 2; ++cam) {
      // The lighting changed since the background was recorded: the whole frame,
      // background and hand, is brighter or darker.
      backgrounds_[cam].convertTo(frame_, -1, o_.conditions.brightness);
      if (pose) {
        renderer_.RenderShaded(mesh_, rig_.cameras[cam], ShadingOptions{}, &shaded_);
        renderer_.RenderMask(mesh_, rig_.cameras[cam], &mask_);
        if (o_.conditions.brightness != 1.0) {
          shaded_.convertTo(shaded_, -1, o_.conditions.brightness);
        }
        shaded_.copyTo(frame_, mask_);
      }
      AddNoise(&frame_);
      if (failure != nullptr) ApplyFailure(*failure, cam, &noise_rng_, &frame_);
      videos_[cam].write(frame_);
    }
    WriteTruth(o_.background_frames + f, pose, failure);
  }

 private:
  void AddNoise(cv::Mat* frame) {
    if (o_.conditions.noise_sigma <= 0) return;
    cv::Mat noise(frame->size(), CV_16SC3);
    noise_rng_.fill(noise, cv::RNG::NORMAL, 0, o_.conditions.noise_sigma);
    cv::Mat wide;
    frame->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*frame, CV_8UC3);
  }

  void WriteTruth(int frame, const std::optional<HandPose>& pose, const CameraFailure* failure) {
    nlohmann::ordered_json j;
    j["frame"] = frame;
    j["time"] = frame / o_.fps;
    j["hand"] = pose.has_value();
    if (failure != nullptr) j["camera_failure"] = failure->name;
    if (pose) {
      nlohmann::ordered_json angles, joints;
      for (int d = 0; d < kNumDofs; ++d) angles[DofTable()[d].name] = pose->deg[d];
      const auto positions = model_.JointPositions(*pose, o_.hand);
      for (int k = 0; k < kNumMeshJoints; ++k) {
        joints[MeshJointNames()[k]] = {positions[k].x(), positions[k].y(), positions[k].z()};
      }
      j["angles"] = angles;
      j["joints"] = joints;
    }
    truth_ << j.dump() << "\n";
  }

  const ClipOptions& o_;
  const HandModel model_;
  CameraRig rig_;
  const cv::Size size_;
  OffscreenRenderer renderer_;
  cv::RNG noise_rng_;
  std::array<cv::Mat, 2> backgrounds_;
  std::array<cv::VideoWriter, 2> videos_;
  std::ofstream truth_;
  PosedMesh mesh_;
  cv::Mat shaded_, mask_, frame_;
};

// The pose of frame f: between key poses (natural or uniform motion), or the
// script's gestures (moved to over the first half of a segment, then held).
std::optional<HandPose> PoseAt(const ClipOptions& o, int f) {
  const int segment = f / o.frames_per_pose;
  const double t = static_cast<double>(f % o.frames_per_pose) / o.frames_per_pose;
  if (o.script.empty()) {
    return Interpolate(KeyPose(o.motion, o.seed, segment), KeyPose(o.motion, o.seed, segment + 1),
                       t);
  }
  const auto here = ScriptPose(o.script, segment);
  if (!here) return std::nullopt;
  const auto before = segment > 0 ? ScriptPose(o.script, segment - 1) : here;
  return Interpolate(before ? *before : *here, *here, std::min(1.0, 2.0 * t));
}

void WriteClipInfo(const ClipOptions& o, const CameraRig& rig) {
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

}  // namespace

void WriteTestClip(const ClipOptions& o) {
  o.Check();
  ClipWriter writer(o);
  for (int f = 0; f < o.frames; ++f) {
    const CameraFailure* failure =
        o.script.empty() ? nullptr : ScriptFailure(o.script, f / o.frames_per_pose);
    writer.HandFrame(f, PoseAt(o, f), failure);
  }
  WriteClipInfo(o, writer.rig());
}

}  // namespace handpose
