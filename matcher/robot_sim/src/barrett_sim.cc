#include "handpose/robot_sim/barrett_sim.h"

#include <GL/osmesa.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// A link lagging its servo by more than this is touching something: the BH8's
// clutch and stall sensing act on the same kind of threshold.
constexpr double kBlockedDeg = 5.0;
constexpr double kStallSeconds = 0.1;  // blocked this long, the motor stops
constexpr double kOuterMaxDeg = 130.0;
// A motor stalled closing keeps pushing, as the BH8's does against an object:
// its servos aim this far beyond where the links stopped.
constexpr double kSqueezeDeg = 12.0;
constexpr const char* kFingerNames[kBarrettFingers] = {"f1", "f2", "f3"};

// A position servo's force is kp * (ctrl - q): gain kp and bias -kp; zero both
// and it pushes nothing.
void SetServoGain(mjModel* m, int actuator, double kp) {
  m->actuator_gainprm[actuator * mjNGAIN] = kp;
  m->actuator_biasprm[actuator * mjNBIAS + 1] = -kp;
}

}  // namespace

struct BarrettSim::Renderer {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext gl;
  int width = 0, height = 0;
  ~Renderer() {
    if (context != nullptr) {
      mjr_freeContext(&gl);
      mjv_freeScene(&scene);
      OSMesaDestroyContext(context);
    }
  }
};

BarrettSim::BarrettSim(const std::string& path, const SimObject& object, const BarrettSpec& spec)
    : spec_(spec) {
  if (!std::ifstream(path)) throw InputError(path, "cannot open the model");
  char error[1000] = "";
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) {
    // MuJoCo's message spans lines; the error tiers want one.
    std::string message = error;
    for (char& c : message) c = c == '\n' ? ' ' : c;
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw InputError(path, "not a MuJoCo model: " + message);
  }
  const auto id = [&](mjtObj type, const std::string& name) {
    const int i = mj_name2id(model_, type, name.c_str());
    if (i < 0) throw InputError(path, fmt::format("the model has no '{}'", name));
    return i;
  };
  for (int f = 0; f < kBarrettFingers; ++f) {
    const std::string n = kFingerNames[f];
    inner_qpos_[f] = model_->jnt_qposadr[id(mjOBJ_JOINT, n + "_inner")];
    outer_qpos_[f] = model_->jnt_qposadr[id(mjOBJ_JOINT, n + "_outer")];
    inner_act_[f] = id(mjOBJ_ACTUATOR, n + "_inner");
    tip_site_[f] = id(mjOBJ_SITE, n + "_tip");
    outer_act_[f] = id(mjOBJ_ACTUATOR, n + "_outer");
  }
  spread_qpos_ = model_->jnt_qposadr[id(mjOBJ_JOINT, "f1_spread")];
  spread_act_ = id(mjOBJ_ACTUATOR, "spread");
  object_body_ = id(mjOBJ_BODY, "object");
  if (model_->nu != static_cast<int>(servo_kp_.size())) {
    throw InputError(path, fmt::format("the model has {} actuators, not the BH8's 7", model_->nu));
  }
  for (int a = 0; a < model_->nu; ++a) servo_kp_[a] = model_->actuator_gainprm[a * mjNGAIN];
  hand_body_ = id(mjOBJ_BODY, "hand");
  hand_mocap_ = model_->body_mocapid[hand_body_];
  if (hand_mocap_ < 0) throw InputError(path, "the 'hand' body must be a mocap body");
  const int object_geom = id(mjOBJ_GEOM, "object");
  model_->geom_size[3 * object_geom] = object.radius_m;
  model_->geom_size[3 * object_geom + 1] = object.half_length_m;
  model_->body_mass[object_body_] = object.mass_kg;
  data_ = mj_makeData(model_);
  // Every hinge starts at its lower limit: the open hand (motor counts 0).
  for (int j = 0; j < model_->njnt; ++j) {
    if (model_->jnt_type[j] == mjJNT_HINGE)
      data_->qpos[model_->jnt_qposadr[j]] = model_->jnt_range[2 * j];
  }
  const int object_q = model_->jnt_qposadr[model_->body_jntadr[object_body_]];
  if (object.present) {
    // Resting on the post: its bottom where the default cylinder's is.
    data_->qpos[object_q + 2] += object.radius_m - 0.035 + 0.0005;
  } else {
    // The object and its stand parked on the table, out of reach and out of view.
    for (const char* stand : {"post", "lip_a", "lip_b"}) {
      model_->geom_pos[3 * id(mjOBJ_GEOM, stand)] += 1.0;
    }
    data_->qpos[object_q] = -1.0;
    data_->qpos[object_q + 2] = object.radius_m + 0.0005;
  }
  lift_from_ = lift_to_ = data_->mocap_pos[3 * hand_mocap_ + 2];
  StepMotors(0);
  mj_forward(model_, data_);
}

BarrettSim::~BarrettSim() {
  renderer_.reset();
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void BarrettSim::Move(const std::array<bool, kBarrettMotors>& motors, const MotorCounts& counts) {
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (!motors[m]) continue;
    // Switched on again (after T), from where the limp joints came to rest.
    if (m == kSpread) {
      SetServoGain(model_, spread_act_, servo_kp_[spread_act_]);
    } else {
      SetServoGain(model_, inner_act_[m], servo_kp_[inner_act_[m]]);
      SetServoGain(model_, outer_act_[m], servo_kp_[outer_act_[m]]);
    }
    MotorState& s = motors_[m];
    s.target = std::clamp(counts[m], 0, spec_.MaxCounts(m));
    s.moving = std::lround(s.counts) != s.target;
    s.stalled = false;
    s.stall_time = 0;
  }
}

void BarrettSim::Release(const std::array<bool, kBarrettMotors>& motors) {
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (!motors[m]) continue;
    motors_[m].moving = false;
    if (m == kSpread) {
      SetServoGain(model_, spread_act_, 0);
    } else {
      SetServoGain(model_, inner_act_[m], 0);
      SetServoGain(model_, outer_act_[m], 0);
    }
  }
}

void BarrettSim::Stop() {
  for (MotorState& s : motors_) {
    s.target = static_cast<int>(std::lround(s.counts));
    s.moving = false;
  }
}

bool BarrettSim::Moving(const std::array<bool, kBarrettMotors>& motors) const {
  for (int m = 0; m < kBarrettMotors; ++m)
    if (motors[m] && motors_[m].moving) return true;
  return false;
}

void BarrettSim::StepMotors(double dt) {
  for (int f = 0; f < kBarrettFingers; ++f) {
    MotorState& s = motors_[f];
    const double inner = data_->qpos[inner_qpos_[f]] / kDeg;
    const double outer = data_->qpos[outer_qpos_[f]] / kDeg;
    const double inner_want = data_->ctrl[inner_act_[f]] / kDeg;
    const double outer_want = data_->ctrl[outer_act_[f]] / kDeg;
    if (s.moving) {
      const double dir = s.target > s.counts ? 1.0 : -1.0;
      bool blocked = false;
      if (dir > 0 && dt > 0) {
        if (s.breakaway_counts < 0 && inner_want - inner > kBlockedDeg)
          s.breakaway_counts = s.counts;
        blocked = s.breakaway_counts >= 0 &&
                  (outer_want - outer > kBlockedDeg || outer_want >= kOuterMaxDeg);
      }
      if (blocked) {
        s.stall_time += dt;
        if (s.stall_time >= kStallSeconds) {
          s.moving = false;
          s.stalled = true;
        }
      } else {
        s.stall_time = 0;
        const double step = std::min(kFingerSpeed * dt, std::abs(s.target - s.counts));
        s.counts += dir * step;
        if (std::abs(s.target - s.counts) < 0.5) s.moving = false;
      }
    }
    // Opened back past the point the clutch slipped: the links are coupled again.
    if (s.breakaway_counts >= 0 && s.counts < s.breakaway_counts - 100) s.breakaway_counts = -1;
    const double held = s.breakaway_counts >= 0 ? s.breakaway_counts : s.counts;
    const double inner_deg = InnerDegFromCounts(held, spec_);
    // After breakaway the motor's travel that drove the inner link drives the
    // outer one: the finger keeps curling at the same overall rate.
    double outer_deg = OuterDegFromCounts(s.counts, spec_);
    if (s.breakaway_counts >= 0)
      outer_deg += (s.counts - s.breakaway_counts) / spec_.inner_counts_per_deg;
    const double squeeze = s.stalled && s.target > s.counts ? kSqueezeDeg : 0.0;
    data_->ctrl[inner_act_[f]] = (inner_deg + squeeze) * kDeg;
    data_->ctrl[outer_act_[f]] = (std::min(outer_deg, kOuterMaxDeg) + squeeze) * kDeg;
  }
  MotorState& s = motors_[kSpread];
  if (s.moving) {
    const double want = data_->ctrl[spread_act_] / kDeg;
    const double actual = data_->qpos[spread_qpos_] / kDeg;
    if (std::abs(want - actual) > 2 * kBlockedDeg && dt > 0) {
      s.stall_time += dt;
      if (s.stall_time >= kStallSeconds) s.moving = false, s.stalled = true;
    } else {
      s.stall_time = 0;
      const double dir = s.target > s.counts ? 1.0 : -1.0;
      s.counts += dir * std::min(kSpreadSpeed * dt, std::abs(s.target - s.counts));
      if (std::abs(s.target - s.counts) < 0.5) s.moving = false;
    }
  }
  data_->ctrl[spread_act_] = s.counts / spec_.spread_counts_per_deg * kDeg;
}

void BarrettSim::Advance(double seconds) {
  const double dt = model_->opt.timestep;
  const double end = data_->time + seconds;
  while (data_->time + 0.5 * dt < end) {
    StepMotors(dt);
    if (lift_start_ >= 0) {
      const double u = std::clamp((data_->time - lift_start_) / lift_seconds_, 0.0, 1.0);
      data_->mocap_pos[3 * hand_mocap_ + 2] = lift_from_ + u * (lift_to_ - lift_from_);
    }
    mj_step(model_, data_);
  }
}

void BarrettSim::Lift(double metres, double seconds) {
  lift_from_ = data_->mocap_pos[3 * hand_mocap_ + 2];
  lift_to_ = lift_from_ + metres;
  lift_start_ = data_->time;
  lift_seconds_ = std::max(seconds, 1e-3);
}

double BarrettSim::hand_height() const { return data_->mocap_pos[3 * hand_mocap_ + 2]; }

double BarrettSim::time() const { return data_->time; }

MotorCounts BarrettSim::Counts() const {
  MotorCounts c;
  for (int m = 0; m < kBarrettMotors; ++m) c[m] = static_cast<int>(std::lround(motors_[m].counts));
  return c;
}

BarrettJoints BarrettSim::Joints() const {
  BarrettJoints j;
  j.spread_deg = data_->qpos[spread_qpos_] / kDeg;
  for (int f = 0; f < kBarrettFingers; ++f) {
    j.fingers[f].inner_deg = data_->qpos[inner_qpos_[f]] / kDeg;
    j.fingers[f].outer_deg = data_->qpos[outer_qpos_[f]] / kDeg;
  }
  return j;
}

Eigen::Vector3d BarrettSim::ObjectPosition() const {
  const double* p = data_->xpos + 3 * object_body_;
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d BarrettSim::TipInHandMm(int finger) const {
  const Eigen::Map<const Eigen::Vector3d> tip(data_->site_xpos + 3 * tip_site_[finger]);
  const Eigen::Map<const Eigen::Vector3d> origin(data_->xpos + 3 * hand_body_);
  // xmat is row-major: its rows are the world axes in the hand frame.
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> world_from_hand(
      data_->xmat + 9 * hand_body_);
  return world_from_hand.transpose() * (tip - origin) * 1000.0;
}

std::array<bool, kBarrettFingers> BarrettSim::FingerContacts() const {
  std::array<bool, kBarrettFingers> touching{};
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const int b1 = model_->geom_bodyid[c.geom1], b2 = model_->geom_bodyid[c.geom2];
    if (b1 != object_body_ && b2 != object_body_) continue;
    const int other = b1 == object_body_ ? b2 : b1;
    const std::string name =
        mj_id2name(model_, mjOBJ_BODY, other) ? mj_id2name(model_, mjOBJ_BODY, other) : "";
    for (int f = 0; f < kBarrettFingers; ++f) {
      if (name.rfind(kFingerNames[f], 0) == 0) touching[f] = true;
    }
  }
  return touching;
}

cv::Mat BarrettSim::Render(int width, int height) {
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>();
    Renderer& r = *renderer_;
    r.width = std::min(width, model_->vis.global.offwidth);
    r.height = std::min(height, model_->vis.global.offheight);
    r.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (r.context == nullptr) throw EnvironmentError("OSMesa", "cannot create a rendering context");
    r.buffer.resize(static_cast<size_t>(model_->vis.global.offwidth) *
                    model_->vis.global.offheight * 4);
    if (!OSMesaMakeCurrent(r.context, r.buffer.data(), GL_UNSIGNED_BYTE,
                           model_->vis.global.offwidth, model_->vis.global.offheight)) {
      throw EnvironmentError("OSMesa", "cannot make the rendering context current");
    }
    mjv_defaultScene(&r.scene);
    mjv_defaultCamera(&r.camera);
    mjv_defaultOption(&r.option);
    mjr_defaultContext(&r.gl);
    mjv_makeScene(model_, &r.scene, 2000);
    mjr_makeContext(model_, &r.gl, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &r.gl);
    r.camera.type = mjCAMERA_FREE;
    r.camera.lookat[0] = 0;
    r.camera.lookat[1] = 0;
    r.camera.lookat[2] = 0.17;
    r.camera.distance = 0.55;
    r.camera.azimuth = 60;
    r.camera.elevation = -15;
  }
  Renderer& r = *renderer_;
  OSMesaMakeCurrent(r.context, r.buffer.data(), GL_UNSIGNED_BYTE, model_->vis.global.offwidth,
                    model_->vis.global.offheight);
  mjv_updateScene(model_, data_, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  const mjrRect viewport{0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.gl);
  cv::Mat rgb(r.height, r.width, CV_8UC3);
  mjr_readPixels(rgb.data, nullptr, viewport, &r.gl);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::flip(bgr, bgr, 0);  // OpenGL rows run bottom up
  return bgr;
}

}  // namespace handpose
