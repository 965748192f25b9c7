#include "handpose/builder/rgbd_clip.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "handpose/builder/offscreen_renderer.h"
#include "handpose/builder/progress_bar.h"
#include "handpose/core/error.h"
#include "handpose/core/text_file.h"
#include "handpose/hand/fingers.h"
#include "rgbd_scene.h"
#include "scene_effects.h"

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
// The Kinect's infrared camera sits 2.5 cm beside its colour camera.
const Eigen::Vector3d kIrOrigin(-0.025, 0, 0);
// The palm centre lies this far from the wrist joint along the hand's +Y (unscaled).
constexpr double kPalmFromWrist = 0.045;

// The open hand the paper starts from (its neutral pose): fingers spread, the
// thumb out.
HandPose NeutralPose() {
  return HandPose::Parse(
      "index_spread=12,ring_spread=10,little_spread=18,thumb_cm_abduction=25,"
      "thumb_cm_flexion=-10",
      "neutral pose");
}

// The fingers at time s in [0, 1] of the flexion family: each finger closes
// part way and opens again twice, a little after the one before it, staying
// in view (the paper's sequences keep every fingertip observable).
HandPose FlexPose(double s) {
  HandPose p = NeutralPose();
  const Dof mcp[4] = {Dof::kIndexMcpFlexion, Dof::kMiddleMcpFlexion, Dof::kRingMcpFlexion,
                      Dof::kLittleMcpFlexion};
  const Dof pip[4] = {Dof::kIndexPipFlexion, Dof::kMiddlePipFlexion, Dof::kRingPipFlexion,
                      Dof::kLittlePipFlexion};
  for (int f = 0; f < 4; ++f) {
    const double phase = 2 * kPi * (2 * s - 0.06 * f);
    const double closing = phase > 0 ? 0.5 - 0.5 * std::cos(phase) : 0.0;
    p[mcp[f]] = 25 * closing;
    p[pip[f]] = 35 * closing;
  }
  const double thumb = 0.5 - 0.5 * std::cos(2 * kPi * 2 * s);
  p[Dof::kThumbMcpFlexion] = 25 * thumb;
  p[Dof::kThumbIpFlexion] = 35 * thumb;
  return p;
}

// How far the roll family moves the hand towards (and away from) the sensor.
constexpr double kRollApproachM = 0.1;

// Where the hand is at time s in [0, 1]: palm towards the sensor, fingers up,
// turning about one axis while moving along another, round a start point
// drawn from the seed.
struct Placement {
  Eigen::Matrix3d rotation;  // hand frame -> sensor frame
  Eigen::Vector3d palm;      // the palm centre, sensor frame
};
Placement PlaceHand(const RgbdClipOptions& o, double s, double side) {
  cv::RNG rng(o.seed * 7368787 + 5);
  // The roll's approach (below) is added to the nearest start, so that the
  // palm's centre comes no nearer than 0.85 m in any family: a thumb stands up
  // to 8 cm out of it towards the sensor, which sees nothing nearer than 0.7 m.
  const double approach = o.motion == RgbdMotion::kRoll ? kRollApproachM : 0.0;
  const Eigen::Vector3d start(rng.uniform(-0.12, 0.12) + side, rng.uniform(-0.06, 0.06),
                              rng.uniform(0.85 + approach, 1.2));
  Eigen::Matrix3d facing;  // columns: the hand's X, Y, Z in the sensor frame
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const double wave = std::sin(2 * kPi * s * 1.5), drift = std::sin(2 * kPi * s);
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  switch (o.motion) {
    case RgbdMotion::kYaw:
      turn = Eigen::AngleAxisd(35 * kDeg * wave, Eigen::Vector3d::UnitY()).toRotationMatrix();
      move = {0.12 * drift, 0, 0};
      break;
    case RgbdMotion::kPitch:
      turn = Eigen::AngleAxisd(30 * kDeg * wave, Eigen::Vector3d::UnitX()).toRotationMatrix();
      move = {0, 0.06 * drift, 0};
      break;
    case RgbdMotion::kRoll:
      turn = Eigen::AngleAxisd(40 * kDeg * wave, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      move = {0, 0, kRollApproachM * drift};
      break;
    case RgbdMotion::kFlex:
      move = {0.04 * drift, 0.02 * drift, 0};
      break;
  }
  return {turn * facing, start + move};
}

PinholeCamera CameraFor(const RgbdIntrinsics& k, const Placement& p, double palm_offset,
                        const Eigen::Vector3d& origin) {
  PinholeCamera c;
  c.width = k.width;
  c.height = k.height;
  c.fx = k.fx;
  c.fy = k.fy;
  c.cx = k.cx;
  c.cy = k.cy;
  c.camera_from_hand.linear() = p.rotation;
  c.camera_from_hand.translation() =
      p.palm - p.rotation * Eigen::Vector3d(0, palm_offset, 0) - origin;
  return c;
}

// A point of the ground truth: sensor frame (metres) and colour image (pixels).
nlohmann::ordered_json TruthPoint(const Eigen::Vector3d& p, const RgbdIntrinsics& k) {
  return {{"xyz", {p.x(), p.y(), p.z()}},
          {"px", {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy}}};
}

// Whether the sensor sees point p of the hand: inside its range, and the
// hand's nearest surface round its pixel is p's (within 15 mm), not another
// finger in front of it.
bool Visible(const Eigen::Vector3d& p, const cv::Mat& hand_depth, const RgbdIntrinsics& k) {
  if (p.z() < internal::kKinectNearM) return false;
  const int u = static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx));
  const int v = static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy));
  float nearest = 0;
  for (int y = v - 1; y <= v + 1; ++y) {
    for (int x = u - 1; x <= u + 1; ++x) {
      if (x < 0 || y < 0 || x >= hand_depth.cols || y >= hand_depth.rows) continue;
      const float z = hand_depth.at<float>(y, x);
      if (z > 0 && (nearest == 0 || z < nearest)) nearest = z;
    }
  }
  return nearest > 0 && nearest > p.z() - 0.015;
}

// The ends of the fingers and the middle of the palm's surface, as a sensor
// sees them: each fingertip is the skin point farthest along its distal bone
// (with whether the sensor sees it, or another finger hides it), the palm
// centre the palm's surface point (facing out of the palm) over the mean of
// the wrist and the four knuckles.
nlohmann::ordered_json HandTruth(const PosedMesh& mesh,
                                 const std::array<Eigen::Vector3d, kNumMeshJoints>& joints,
                                 const Eigen::Isometry3d& sensor_from_hand, Handedness hand,
                                 const cv::Mat& hand_depth, const RgbdIntrinsics& k) {
  nlohmann::ordered_json tips;
  for (int f = 0; f < kNumFingers; ++f) {
    const int tip = TipJoint(static_cast<Finger>(f));
    const Eigen::Vector3d along = (joints[tip] - joints[tip - 1]).normalized();
    Eigen::Vector3d best = joints[tip];
    double reach = -1e9;
    for (const Eigen::Vector3f& v : mesh.positions) {
      const Eigen::Vector3d p = v.cast<double>();
      if ((p - joints[tip]).norm() > 0.02) continue;
      if (const double r = (p - joints[tip]).dot(along); r > reach) {
        reach = r;
        best = p;
      }
    }
    const Eigen::Vector3d in_sensor = sensor_from_hand * best;
    nlohmann::ordered_json point = TruthPoint(in_sensor, k);
    point["visible"] = Visible(in_sensor, hand_depth, k);
    tips[FingerName(static_cast<Finger>(f))] = point;
  }
  const Eigen::Vector3d centre =
      (joints[0] + joints[6] + joints[11] + joints[16] + joints[21]) / 5.0;
  Eigen::Vector3d surface = centre;
  double height = -1e9;
  for (const Eigen::Vector3f& v : mesh.positions) {
    const Eigen::Vector3d p = v.cast<double>();
    if (std::hypot(p.x() - centre.x(), p.y() - centre.y()) > 0.012) continue;
    if (p.z() > height) {
      height = p.z();
      surface = p;
    }
  }
  return {{"hand", HandednessName(hand)},
          {"palm", TruthPoint(sensor_from_hand * surface, k)},
          {"fingertips", tips}};
}

class RgbdClipWriter {
 public:
  explicit RgbdClipWriter(const RgbdClipOptions& o)
      : o_(o),
        model_(HandModel::Load(o.mesh_path, o.shape)),
        renderer_(o.intrinsics.width, o.intrinsics.height),
        scene_(o.seed, o.person, o.objects),
        sequence_(o.out_dir, o.intrinsics) {
    shading_.skin_rgb = internal::SkinRgb(static_cast<int>(o.skin));
    if (o.sleeve) {
      // Cloth of a colour that is not skin's (blue, green, grey or black): a
      // skin-coloured sleeve is a forearm to any colour rule.
      static const cv::Vec3f kCloth[] = {
          {0.15f, 0.25f, 0.6f}, {0.2f, 0.45f, 0.25f}, {0.45f, 0.45f, 0.48f}, {0.08f, 0.08f, 0.1f}};
      const cv::Vec3f cloth = kCloth[o.seed % 4];
      // The cuff a little below the wrist joint: the hand ends at the wrist.
      for (const Eigen::Vector3f& p : model_.rest_positions())
        shading_.vertex_rgb.push_back(p.y() < -0.01f ? cloth : shading_.skin_rgb);
    }
    truth_ = std::ofstream(o.out_dir + "/ground_truth.jsonl.partial");
    if (!truth_) throw InputError(o.out_dir + "/ground_truth.jsonl", "cannot write");
  }

  void Frame(int f) {
    const RgbdIntrinsics& k = o_.intrinsics;
    const double s = o_.frames > 1 ? static_cast<double>(f) / (o_.frames - 1) : 0;
    const double t = f / k.fps;
    const cv::Size size(k.width, k.height);
    const Eigen::Vector3f light(-0.3f, -0.5f, -1.0f);
    internal::SceneView colour, ir;
    scene_.Render(t, Eigen::Vector3d::Zero(), k.fx, k.fy, k.cx, k.cy, size, light, &colour);
    scene_.Render(t, kIrOrigin, k.fx, k.fy, k.cx, k.cy, size, light, &ir);
    nlohmann::ordered_json hands = nlohmann::ordered_json::array();
    hands.push_back(DrawHand(s, o_.hand, 0.0, &colour, &ir));
    if (o_.second_hand) {
      const Handedness other =
          o_.hand == Handedness::kRight ? Handedness::kLeft : Handedness::kRight;
      hands.push_back(DrawHand(s, other, o_.hand == Handedness::kRight ? -0.3 : 0.3, &colour, &ir));
    }
    RgbdFrame out;
    out.index = f;
    out.time_s = t;
    out.bgr = ColourImage(colour.rgb, f);
    cv::Mat depth = ir.depth;
    internal::KinectDepthModel(ir.albedo, k.fx, o_.seed * 100003 + f, &depth);
    depth = internal::RegisterDepth(depth, kIrOrigin, k.fx, k.fy, k.cx, k.cy);
    depth.convertTo(out.depth, CV_16UC1, k.depth_units_per_m);
    sequence_.Write(out);
    nlohmann::ordered_json line = {{"frame", f}, {"time", t}, {"hands", hands}};
    truth_ << line.dump() << "\n";
  }

  void Finish() {
    truth_.close();
    if (!truth_) throw EnvironmentError(o_.out_dir + "/ground_truth.jsonl", "cannot write");
    std::filesystem::rename(o_.out_dir + "/ground_truth.jsonl.partial",
                            o_.out_dir + "/ground_truth.jsonl");
    sequence_.Finish();
  }

 private:
  // One hand into both views (z-buffered against the room); its ground truth.
  nlohmann::ordered_json DrawHand(double s, Handedness hand, double side,
                                  internal::SceneView* colour, internal::SceneView* ir) {
    const HandPose pose = o_.motion == RgbdMotion::kFlex ? FlexPose(s) : NeutralPose();
    model_.Pose(pose, hand, &mesh_);
    const Placement place = PlaceHand(o_, s, side);
    const double palm_offset = kPalmFromWrist * o_.shape.scale;
    const PinholeCamera cam = CameraFor(o_.intrinsics, place, palm_offset, Eigen::Vector3d::Zero());
    const PinholeCamera ir_cam = CameraFor(o_.intrinsics, place, palm_offset, kIrOrigin);
    renderer_.RenderShaded(mesh_, cam, shading_, &hand_bgr_, &hand_depth_);
    const auto joints = model_.JointPositions(pose, hand);
    nlohmann::ordered_json truth =
        HandTruth(mesh_, joints, cam.camera_from_hand, hand, hand_depth_, o_.intrinsics);
    Compose(colour);
    renderer_.RenderShaded(mesh_, ir_cam, shading_, &hand_bgr_, &hand_depth_);
    Compose(ir);
    return truth;
  }

  // The hand just rendered over a view of the room where it is nearer.
  void Compose(internal::SceneView* view) const {
    for (int y = 0; y < hand_depth_.rows; ++y) {
      for (int x = 0; x < hand_depth_.cols; ++x) {
        const float z = hand_depth_.at<float>(y, x);
        if (z <= 0 || z >= view->depth.at<float>(y, x)) continue;
        const cv::Vec3b b = hand_bgr_.at<cv::Vec3b>(y, x);
        view->rgb.at<cv::Vec3f>(y, x) = cv::Vec3f(b[2], b[1], b[0]) / 255.0f;
        view->depth.at<float>(y, x) = z;
        view->albedo.at<float>(y, x) = 0.6f;  // skin and cloth both reflect the projector's light
      }
    }
  }

  // The room's light on the colour image, and the camera's noise.
  cv::Mat ColourImage(const cv::Mat& rgb, int f) {
    cv::Mat bgr(rgb.size(), CV_8UC3);
    const bool mixed = o_.lighting == RgbdLighting::kMixed;
    // Artificial light is warm; daylight through a window on the left adds a
    // cooler, brighter light falling off across the room.
    const cv::Vec3f warm(1.08f, 0.95f, 0.78f);  // R, G, B
    for (int y = 0; y < rgb.rows; ++y) {
      for (int x = 0; x < rgb.cols; ++x) {
        const cv::Vec3f c = rgb.at<cv::Vec3f>(y, x);
        cv::Vec3f lit(c[0] * warm[0], c[1] * warm[1], c[2] * warm[2]);
        if (mixed) {
          const float window = 0.45f * (1.0f - static_cast<float>(x) / rgb.cols);
          lit = lit * 0.8f + cv::Vec3f(c[0] * 0.95f, c[1], c[2] * 1.08f) * window;
        }
        bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(255 * lit[2]),
                                            cv::saturate_cast<uint8_t>(255 * lit[1]),
                                            cv::saturate_cast<uint8_t>(255 * lit[0]));
      }
    }
    cv::RNG rng(o_.seed * 1000003 + f);
    internal::AddSensorNoise(2.0, 0.3, &rng, &bgr);
    return bgr;
  }

  const RgbdClipOptions& o_;
  const HandModel model_;
  OffscreenRenderer renderer_;
  internal::RgbdScene scene_;
  RgbdSequenceWriter sequence_;
  ShadingOptions shading_;
  std::ofstream truth_;
  PosedMesh mesh_;
  cv::Mat hand_bgr_, hand_depth_;
};

void WriteClipJson(const RgbdClipOptions& o) {
  nlohmann::ordered_json j = {{"seed", o.seed},
                              {"frames", o.frames},
                              {"motion", RgbdMotionName(o.motion)},
                              {"lighting", RgbdLightingName(o.lighting)},
                              {"skin", SkinToneName(o.skin)},
                              {"hand", HandednessName(o.hand)},
                              {"sleeve", o.sleeve},
                              {"person", o.person},
                              {"objects", o.objects},
                              {"second_hand", o.second_hand},
                              {"hand_shape", nlohmann::json::parse(o.shape.ToJson())},
                              {"sensor", "Kinect v1 model: 0.7-6 m, 1/8 px disparity steps"}};
  WriteTextFile(o.out_dir + "/clip.json", j.dump(2) + "\n");
}

}  // namespace

const char* RgbdMotionName(RgbdMotion m) {
  static const char* kNames[] = {"yaw", "pitch", "roll", "flex"};
  return kNames[static_cast<int>(m)];
}

RgbdMotion RgbdMotionNamed(const std::string& name) {
  for (const RgbdMotion m :
       {RgbdMotion::kYaw, RgbdMotion::kPitch, RgbdMotion::kRoll, RgbdMotion::kFlex}) {
    if (name == RgbdMotionName(m)) return m;
  }
  throw InputError("--motion",
                   fmt::format("unknown RGB-D motion '{}' (yaw, pitch, roll, flex)", name));
}

const char* RgbdLightingName(RgbdLighting l) {
  return l == RgbdLighting::kMixed ? "mixed" : "artificial";
}

RgbdLighting RgbdLightingNamed(const std::string& name) {
  if (name == "artificial") return RgbdLighting::kArtificial;
  if (name == "mixed") return RgbdLighting::kMixed;
  throw InputError("--lighting", fmt::format("unknown lighting '{}' (artificial, mixed)", name));
}

void RgbdClipOptions::Check() const {
  if (out_dir.empty()) throw InputError("--out", "an output folder is needed");
  if (frames < 1) throw InputError("--frames", "must be at least 1");
  intrinsics.Check("RGB-D clip");
  shape.Check();
}

void WriteRgbdClip(const RgbdClipOptions& o, bool progress) {
  o.Check();
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir, "cannot create the folder: " + ec.message());
  RgbdClipWriter writer(o);
  std::optional<ProgressBar> bar;
  if (progress) bar.emplace(o.frames, "frames");
  for (int f = 0; f < o.frames; ++f) {
    writer.Frame(f);
    if (bar) bar->Update(f + 1);
  }
  if (bar) bar->Finish();
  WriteClipJson(o);
  writer.Finish();
}

}  // namespace handpose
