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

#include "handpose/builder/arm_motion.h"
#include "handpose/builder/lens_renderer.h"
#include "handpose/builder/natural_pose_prior.h"
#include "handpose/builder/offscreen_renderer.h"
#include "handpose/builder/synergy_motion.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/text_file.h"
#include "handpose/rig/camera_rig.h"
#include "scene_effects.h"

namespace handpose {
namespace {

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
  if (motion == Motion::kSynergy) return SynergyKeyPose(seed, k);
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
  const bool wb_ok = std::all_of(c.white_balance.begin(), c.white_balance.end(),
                                 [](double w) { return w > 0.5 && w < 2; });
  if (c.orbit_deg < 0 || c.orbit_deg > 45 || c.distance_spread < 0 || c.distance_spread > 0.5 ||
      c.roll_deg < 0 || c.roll_deg > 90 || c.noise_sigma < 0 || c.shot_noise < 0 ||
      c.shot_noise > 10 || !(c.brightness > 0.2 && c.brightness < 3) || !wb_ok || c.drift < 0 ||
      c.drift > 0.5 || c.jpeg_quality < 0 || c.jpeg_quality > 100) {
    throw InputError("clip conditions",
                     "out of range (orbit <= 45, distance <= 0.5, roll <= 90, noise >= 0, shot "
                     "noise <= 10, brightness in (0.2, 3), white balance in (0.5, 2), drift <= "
                     "0.5, JPEG quality 0..100)");
  }
  if (c.backdrop == Backdrop::kPhoto) internal::PhotoFiles(c.photos_dir);  // throws when none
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
        noise_rng_(o.seed * 7 + 3) {
    for (int cam = 0; cam < 2; ++cam) {
      rig_.cameras[cam] = Perturbed(rig_.cameras[cam], o.conditions, o.seed, cam);
      cameras_[cam] = std::make_unique<LensRenderer>(rig_.cameras[cam]);
      backgrounds_[cam] = Backdrop(cam);
      if (o.conditions.clutter) internal::AddShapes(&backgrounds_[cam], o.seed, cam);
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
        internal::JpegRoundTrip(o.conditions.jpeg_quality, &frame);  // the same camera
        videos_[cam].write(frame);
      }
    }
    truth_.open(o.out_dir + "/ground_truth.jsonl");
    if (!truth_) throw InputError(o.out_dir + "/ground_truth.jsonl", "cannot write");
    for (int cam = 0; cam < 2; ++cam) {
      std::filesystem::create_directories(fmt::format("{}/masks/cam{}", o.out_dir, cam));
    }
    shading_ = Shading();
  }

  const CameraRig& rig() const { return rig_; }

  // Frame f of the motion: the hand at `poses` (several instants within the
  // frame when it is motion-blurred), or none, with the whole arm at `arms`
  // (one per pose) when the clip moves it; a camera failure or not.
  void HandFrame(int f, const std::vector<HandPose>& poses, const std::vector<ArmPlacement>& arms,
                 const CameraFailure* failure) {
    const ClipConditions& c = o_.conditions;
    // The lighting of this frame: the change since the background, and the drift so far.
    const double progress = o_.frames > 1 ? static_cast<double>(f) / (o_.frames - 1) : 0;
    const double gain = c.brightness * (1.0 - c.drift * progress);
    const cv::Vec3d wb(c.white_balance[0] * (1 + 0.5 * c.drift * progress), c.white_balance[1],
                       c.white_balance[2] * (1 - 0.5 * c.drift * progress));
    for (int cam = 0; cam < 2; ++cam) {
      cv::Mat truth = cv::Mat::zeros(size_, CV_8UC1);
      cv::Mat sum = cv::Mat::zeros(size_, CV_32FC3);
      for (size_t k = 0; k < std::max<size_t>(1, poses.size()); ++k) {
        cv::Mat frame = backgrounds_[cam].clone();
        if (c.moving_object) MovingObject(f + static_cast<double>(k) / 3, cam, &frame);
        if (!poses.empty())
          Compose(poses[k], arms.empty() ? nullptr : &arms[k], cam, &frame,
                  k == poses.size() / 2 ? &truth : nullptr);
        cv::accumulate(frame, sum);
      }
      sum.convertTo(frame_, CV_8UC3, 1.0 / std::max<size_t>(1, poses.size()));
      internal::ApplyLighting(gain, wb, &frame_);
      AddNoise(&frame_);
      internal::JpegRoundTrip(c.jpeg_quality, &frame_);
      if (failure != nullptr) ApplyFailure(*failure, cam, &noise_rng_, &frame_);
      videos_[cam].write(frame_);
      WriteImage(
          fmt::format("{}/masks/cam{}/{:06d}.png", o_.out_dir, cam, o_.background_frames + f),
          truth);
    }
    const size_t middle = poses.size() / 2;
    WriteTruth(o_.background_frames + f,
               poses.empty() ? std::nullopt : std::optional<HandPose>(poses[middle]),
               arms.empty() ? nullptr : &arms[middle], failure);
  }

 private:
  void AddNoise(cv::Mat* frame) {
    if (o_.conditions.shot_noise > 0) {
      internal::AddSensorNoise(o_.conditions.noise_sigma, o_.conditions.shot_noise, &noise_rng_,
                               frame);
      return;
    }
    if (o_.conditions.noise_sigma <= 0) return;
    cv::Mat noise(frame->size(), CV_16SC3);
    noise_rng_.fill(noise, cv::RNG::NORMAL, 0, o_.conditions.noise_sigma);
    cv::Mat wide;
    frame->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*frame, CV_8UC3);
  }

  cv::Mat Backdrop(int cam) const {
    switch (o_.conditions.backdrop) {
      case Backdrop::kClutter:
        return internal::ClutterBackground(size_, o_.seed, cam);
      case Backdrop::kPhoto: {
        const auto files = internal::PhotoFiles(o_.conditions.photos_dir);
        const cv::Mat photo = ReadBgrImage(files[(o_.seed * 31 + cam) % files.size()]);
        return internal::PhotoBackground(photo, size_, o_.seed, cam);
      }
      case Backdrop::kSmooth:
        break;
    }
    return internal::SmoothBackground(size_, o_.seed, cam);
  }

  // The skin colour, and a sleeve's cloth over the forearm from a random point
  // on (and over the upper arm, whose vertices come after the model's).
  ShadingOptions Shading() const {
    ShadingOptions s;
    s.skin_rgb = internal::SkinRgb(static_cast<int>(o_.conditions.skin));
    if (!o_.conditions.sleeve) return s;
    cv::RNG rng(o_.seed * 6007 + 29);
    const float cut = static_cast<float>(-rng.uniform(0.03, 0.18));  // metres below the wrist
    const cv::Vec3f cloth(static_cast<float>(rng.uniform(0.05, 0.9)),
                          static_cast<float>(rng.uniform(0.05, 0.9)),
                          static_cast<float>(rng.uniform(0.05, 0.9)));
    for (const Eigen::Vector3f& p : model_.rest_positions()) {
      s.vertex_rgb.push_back(p.y() < cut ? cloth : s.skin_rgb);
    }
    return s;
  }

  // The hand at `pose` (and the arm at *arm) over `frame`: its shadow first,
  // then the shaded hand; its silhouette into *truth when asked.
  void Compose(const HandPose& pose, const ArmPlacement* arm, int cam, cv::Mat* frame,
               cv::Mat* truth) {
    model_.Pose(pose, o_.hand, &mesh_);
    if (arm != nullptr) {
      PlaceArm(*arm, o_.shape, &mesh_);
      // The sleeve goes on up the arm.
      if (!shading_.vertex_rgb.empty())
        shading_.vertex_rgb.resize(mesh_.positions.size(), shading_.vertex_rgb.back());
    }
    cameras_[cam]->RenderShaded(mesh_, shading_, &shaded_);
    cameras_[cam]->RenderMask(mesh_, &mask_);
    if (o_.conditions.shadow) {
      // The light is above and to one side of each camera: the shadow falls below and beside.
      const cv::Point offset(cam == 0 ? 9 : -7, 11);
      internal::CastShadow(mask_, offset, 0.6, frame);
    }
    shaded_.copyTo(*frame, mask_);
    if (truth != nullptr) mask_.copyTo(*truth);
  }

  // A box crossing the scene from left to right over the clip, in front of the background.
  void MovingObject(double f, int cam, cv::Mat* frame) const {
    cv::RNG rng(o_.seed * 911 + cam);
    const cv::Scalar colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    const int w = size_.width / 5, h = size_.height / 4;
    const int x = static_cast<int>(-w + (size_.width + w) * f / std::max(1, o_.frames));
    const int y = rng.uniform(0, size_.height - h);
    cv::rectangle(*frame, {x, y, w, h}, colour, cv::FILLED);
  }

  void WriteTruth(int frame, const std::optional<HandPose>& pose, const ArmPlacement* arm,
                  const CameraFailure* failure) {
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
      if (arm != nullptr) AddArmTruth(*arm, &j);
    }
    truth_ << j.dump() << "\n";
  }

  // The arm's joints and the hand's placement, rig frame.
  void AddArmTruth(const ArmPlacement& arm, nlohmann::ordered_json* j) const {
    const auto xyz = [](const Eigen::Vector3d& v) { return std::array{v.x(), v.y(), v.z()}; };
    const ArmJoints a = ArmJointsOf(arm, o_.shape);
    (*j)["arm"] = {{"wrist", xyz(a.wrist)},
                   {"elbow", xyz(a.elbow)},
                   {"shoulder", xyz(a.shoulder)},
                   {"wrist_vector", xyz(a.wrist_vector)},
                   {"elbow_vector", xyz(a.elbow_vector)}};
    const Eigen::Quaterniond q(arm.rig_from_hand.linear());
    (*j)["placement"] = {{"position", xyz(a.wrist)},
                         {"rotation", std::array{q.w(), q.x(), q.y(), q.z()}}};
  }

  const ClipOptions& o_;
  const HandModel model_;
  CameraRig rig_;
  const cv::Size size_;
  std::array<std::unique_ptr<LensRenderer>, 2> cameras_;  // through each camera's lens
  cv::RNG noise_rng_;
  std::array<cv::Mat, 2> backgrounds_;
  std::array<cv::VideoWriter, 2> videos_;
  std::ofstream truth_;
  ShadingOptions shading_;
  PosedMesh mesh_;
  cv::Mat shaded_, mask_, frame_;
};

// The pose of frame f: between key poses (natural or uniform motion), or the
// script's gestures (moved to over the first half of a segment, then held).
std::optional<HandPose> PoseAt(const ClipOptions& o, double f) {
  const int segment = static_cast<int>(std::floor(f / o.frames_per_pose));
  const double t = (f - segment * o.frames_per_pose) / o.frames_per_pose;
  if (o.script.empty()) {
    const HandPose a = KeyPose(o.motion, o.seed, segment);
    const HandPose b = KeyPose(o.motion, o.seed, segment + 1);
    return o.motion == Motion::kSynergy ? SynergyTransition(a, b, t, o.seed, segment)
                                        : Interpolate(a, b, t);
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
  meta["motion"] = o.motion == Motion::kNatural ? "natural (with scripted gestures)"
                   : o.motion == Motion::kSynergy
                       ? "synergy (a second natural-motion model, with fingerspelling)"
                       : "uniform";
  if (!o.script.empty()) meta["script"] = o.script;
  meta["frames_per_pose"] = o.frames_per_pose;
  meta["conditions"] = ConditionsJson(o.conditions);
  meta["hand"] = HandednessName(o.hand);
  meta["hand_shape"] = nlohmann::json::parse(o.shape.ToJson());
  meta["rig"] = rig.ToYaml();  // as recorded, perturbations included
  meta["arm"] = o.arm;
  std::ofstream(o.out_dir + "/clip.json") << meta.dump(2) << "\n";
  WriteTextFile(o.out_dir + "/rig.yaml", rig.ToYaml());
}

}  // namespace

const char* BackdropName(Backdrop b) {
  return b == Backdrop::kClutter ? "clutter" : b == Backdrop::kPhoto ? "photo" : "smooth";
}

const char* MotionName(Motion m) {
  return m == Motion::kSynergy ? "synergy" : m == Motion::kUniform ? "uniform" : "natural";
}

Motion MotionNamed(const std::string& name) {
  for (const Motion m : {Motion::kNatural, Motion::kSynergy, Motion::kUniform}) {
    if (name == MotionName(m)) return m;
  }
  throw InputError("--motion", fmt::format("unknown motion '{}'", name));
}

const char* SkinToneName(SkinTone t) {
  return t == SkinTone::kDark ? "dark" : t == SkinTone::kMedium ? "medium" : "light";
}

nlohmann::ordered_json ConditionsJson(const ClipConditions& c) {
  nlohmann::ordered_json j = {{"orbit_deg", c.orbit_deg},
                              {"distance_spread", c.distance_spread},
                              {"roll_deg", c.roll_deg},
                              {"noise_sigma", c.noise_sigma},
                              {"shot_noise", c.shot_noise},
                              {"brightness", c.brightness},
                              {"white_balance", c.white_balance},
                              {"drift", c.drift},
                              {"backdrop", BackdropName(c.backdrop)},
                              {"clutter", c.clutter},
                              {"shadow", c.shadow},
                              {"jpeg_quality", c.jpeg_quality},
                              {"motion_blur", c.motion_blur},
                              {"sleeve", c.sleeve},
                              {"skin", SkinToneName(c.skin)},
                              {"moving_object", c.moving_object}};
  if (c.backdrop == Backdrop::kPhoto) j["photos_dir"] = c.photos_dir;
  return j;
}

void WriteTestClip(const ClipOptions& o) {
  o.Check();
  ClipWriter writer(o);
  for (int f = 0; f < o.frames; ++f) {
    const CameraFailure* failure =
        o.script.empty() ? nullptr : ScriptFailure(o.script, f / o.frames_per_pose);
    // A blurred frame is the mean of three instants a third of a frame apart.
    std::vector<HandPose> poses;
    std::vector<ArmPlacement> arms;
    for (const double dt : o.conditions.motion_blur ? std::vector<double>{-1.0 / 3, 0, 1.0 / 3}
                                                    : std::vector<double>{0}) {
      const double t = std::max(0.0, f + dt);
      const auto p = PoseAt(o, t);
      if (!p) continue;
      poses.push_back(*p);
      if (o.arm) arms.push_back(ArmMotionAt(o.seed, o.hand, t / o.frames_per_pose));
    }
    writer.HandFrame(f, poses, arms, failure);
  }
  WriteClipInfo(o, writer.rig());
}

}  // namespace handpose
