#include "handpose/robot_sim/barrett_serial_server.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "barrett_firmware.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "lift_on_grasp.h"
#include "pseudo_terminal.h"

namespace handpose {
namespace {

constexpr const char* kBanner = "Barrett Technology BH8-262 hand (handrobot-sim)";
constexpr size_t kMaxLine = 80;

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double Round(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

}  // namespace

void SimServerOptions::Check() const {
  if (!(log_every_s > 0) || !(frame_every_s > 0)) {
    throw InputError("handrobot-sim", "log and frame intervals must be positive");
  }
  if (frame_width < 16 || frame_height < 16 || frame_width > 640 || frame_height > 480) {
    throw InputError("handrobot-sim", "frames must be 16x16 to 640x480");
  }
  if (duration_s < 0 || lift_on_grasp_m < 0 || lift_on_grasp_m > 0.5) {
    throw InputError("handrobot-sim", "duration must be >= 0, lift in [0, 0.5] m");
  }
  if (!frames_dir.empty() && !std::filesystem::is_directory(frames_dir)) {
    throw InputError(frames_dir, "the frames folder does not exist");
  }
}

BarrettSerialServer::BarrettSerialServer(BarrettSim* sim, const SimServerOptions& options)
    : sim_(sim), options_(options) {
  options_.Check();
  line_out_ = std::make_unique<internal::PseudoTerminal>(options_.link_path);
  firmware_ = std::make_unique<internal::BarrettFirmware>(sim_);
  lift_ = std::make_unique<internal::LiftOnGrasp>(options_.lift_on_grasp_m);
  if (!options_.log_path.empty()) {
    log_.open(options_.log_path);
    if (!log_) throw InputError(options_.log_path, "cannot write the log");
  }
}

BarrettSerialServer::~BarrettSerialServer() = default;

const std::string& BarrettSerialServer::pty_path() const { return line_out_->path(); }

// One JSON line of the log: the event's fields after the times.
void BarrettSerialServer::LogEvent(nlohmann::ordered_json event) {
  if (!log_) return;
  nlohmann::ordered_json j;
  j["t"] = Round(sim_->time(), 1e4);
  j["wall"] = Round(UnixSeconds(), 1e4);
  for (auto& [key, value] : event.items()) j[key] = value;
  // Command lines from the wire need not be UTF-8.
  log_ << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

void BarrettSerialServer::LogState(double wall) {
  if (!log_) return;
  const MotorCounts c = sim_->Counts();
  const BarrettJoints jd = sim_->Joints();
  const Eigen::Vector3d o = sim_->ObjectPosition();
  const auto touch = sim_->FingerContacts();
  nlohmann::ordered_json j;
  j["t"] = Round(sim_->time(), 1e4);
  j["wall"] = Round(wall, 1e4);
  j["counts"] = c;
  j["targets"] = {sim_->motor(0).target, sim_->motor(1).target, sim_->motor(2).target,
                  sim_->motor(3).target};
  nlohmann::ordered_json joints;
  joints["spread"] = Round(jd.spread_deg, 100);
  for (int f = 0; f < kBarrettFingers; ++f) {
    joints[fmt::format("f{}_inner", f + 1)] = Round(jd.fingers[f].inner_deg, 100);
    joints[fmt::format("f{}_outer", f + 1)] = Round(jd.fingers[f].outer_deg, 100);
  }
  j["joints_deg"] = joints;
  j["object"] = {Round(o.x(), 1e4), Round(o.y(), 1e4), Round(o.z(), 1e4)};
  j["contacts"] = {touch[0], touch[1], touch[2]};
  j["hand_z"] = Round(sim_->hand_height(), 1e4);
  log_ << j.dump() << "\n";
}

void BarrettSerialServer::OnByte(char c) {
  if (busy_) {
    pending_input_ += c;  // the firmware reads the next command after the prompt
    return;
  }
  if (c == '\n') return;
  if (c == '\r') {
    line_out_->Write("\r\n");
    const std::string line = line_;
    line_.clear();
    Execute(line);
    return;
  }
  if (c == '\b' || c == 0x7f) {
    if (!line_.empty()) line_.pop_back(), line_out_->Write("\b \b");
    return;
  }
  // The firmware's line buffer is short: what does not fit is dropped, not
  // echoed, and the line fails as an unknown command.
  if (line_.size() >= kMaxLine) return;
  line_ += c;
  line_out_->Write(std::string(1, c));  // echo as typed
}

void BarrettSerialServer::Execute(const std::string& line) {
  if (line.find_first_not_of(" \t") == std::string::npos) {
    line_out_->Write(std::string(kBarrettPrompt));
    return;
  }
  ++summary_.commands;
  const internal::FirmwareReply reply = firmware_->Execute(line);
  if (reply.motion) {
    // The prompt comes when the motion ends (FinishMotion).
    busy_ = true;
    busy_motors_ = reply.motors;
    busy_line_ = line;
    return;
  }
  std::string text = reply.text;
  if (reply.error != kErrNone) {
    ++summary_.errors;
    text += fmt::format("ERR {}\r\n", reply.error);
  }
  LogEvent({{"event", "command"}, {"line", line}, {"error", reply.error}});
  line_out_->Write(text + std::string(kBarrettPrompt));
}

void BarrettSerialServer::FinishMotion() {
  busy_ = false;
  LogEvent({{"event", "command"}, {"line", busy_line_}, {"error", 0}});
  line_out_->Write(std::string(kBarrettPrompt));
  // Bytes the host sent during the motion, as the firmware reads them now.
  const std::string input = std::move(pending_input_);
  pending_input_.clear();
  for (const char c : input) OnByte(c);
}

void BarrettSerialServer::OnHangup() {
  // The host closed the line: stop where the hand is, forget the half-typed
  // command, and wait for the next host.
  host_ = false;
  sim_->Stop();
  busy_ = false;
  line_.clear();
  pending_input_.clear();
  ++summary_.hangups;
  LogEvent({{"event", "hangup"}});
}

SimSnapshot BarrettSerialServer::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SimSnapshot s{sim_->Counts(), sim_->Joints(), sim_->ObjectPosition(), {}};
  for (int f = 0; f < kBarrettFingers; ++f) s.tips_mm[f] = sim_->TipInHandMm(f);
  return s;
}

// The simulation up to the wall clock, the scenario, the log and the frames.
void BarrettSerialServer::Step(double elapsed, double* next_log, double* next_frame) {
  // Real time: catch up with the wall clock, but never by more than 0.1 s at a
  // time (a stall of the process must not become a physics jump).
  const double behind = elapsed - (sim_->time() - sim_start_);
  if (behind > 0) sim_->Advance(std::min(behind, 0.1));
  if (busy_ && !sim_->Moving(busy_motors_)) FinishMotion();
  if (lift_->Step(sim_)) {
    summary_.lifted = true;
    LogEvent({{"event", "lift"}});
  }
  if (elapsed >= *next_log) {
    LogState(UnixSeconds());
    *next_log += options_.log_every_s;
  }
  if (!options_.frames_dir.empty() && elapsed >= *next_frame) {
    const std::string file = fmt::format("sim_{:06d}.png", summary_.frames++);
    WriteImage(options_.frames_dir + "/" + file,
               sim_->Render(options_.frame_width, options_.frame_height));
    LogEvent({{"event", "frame"}, {"file", file}});
    *next_frame += options_.frame_every_s;
  }
}

SimSummary BarrettSerialServer::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double object_z0 = sim_->ObjectPosition().z();
  double next_log = 0, next_frame = 0;
  sim_start_ = sim_->time();
  LogEvent({{"event", "start"}, {"pty", pty_path()}});
  std::string bytes;
  while (!stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (options_.duration_s > 0 && elapsed >= options_.duration_s) break;
    Step(elapsed, &next_log, &next_frame);
    lock.unlock();
    const auto event = line_out_->Wait(1, &bytes);
    lock.lock();
    if (event == internal::PseudoTerminal::Event::kData) {
      if (!host_) {
        host_ = true;
        LogEvent({{"event", "connect"}});
      }
      for (const char c : bytes) OnByte(c);
    } else if (event == internal::PseudoTerminal::Event::kHangup) {
      if (host_) {
        OnHangup();
        if (options_.exit_on_hangup) break;
      }
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } else if (!host_) {
      // Opened but silent so far: greet it as the hand greets at power-up.
      host_ = true;
      LogEvent({{"event", "connect"}});
      line_out_->Write(fmt::format("{}\r\n{}", kBanner, kBarrettPrompt));
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  LogState(UnixSeconds());
  summary_.object_rise_m = sim_->ObjectPosition().z() - object_z0;
  LogEvent({{"event", "end"}, {"object_rise_m", Round(summary_.object_rise_m, 1e4)}});
  return summary_;
}

}  // namespace handpose
