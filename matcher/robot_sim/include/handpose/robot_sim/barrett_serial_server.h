// handrobot-sim's serial side: a pseudo-terminal that speaks the BH8
// supervisory protocol (barrett_protocol.h) to whatever opens it, while a
// BarrettSim steps in real time. Motion commands answer with the prompt when
// the motion ends (reached or stalled), as the hand's firmware does.
#pragma once

#include <atomic>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "handpose/barrett/barrett_protocol.h"
#include "handpose/robot_sim/barrett_sim.h"

namespace handpose {

namespace internal {
class PseudoTerminal;
class BarrettFirmware;
class LiftOnGrasp;
}  // namespace internal

struct SimServerOptions {
  std::string link_path;  // also reachable through this symlink (replaced if present)
  std::string log_path;   // JSON lines of the joint states and events ("" = none)
  double log_every_s = 0.02;
  std::string frames_dir;  // PNG frames of the scene ("" = none)
  double frame_every_s = 0.1;
  int frame_width = 320, frame_height = 240;
  double duration_s = 0;        // 0: until SIGINT or SIGTERM
  double lift_on_grasp_m = 0;   // > 0: lift the hand this far once all fingers hold the object
  bool exit_on_hangup = false;  // stop when the host closes the line
  void Check() const;           // throws InputError
};

// The hand's state, read safely while Run() steps it on another thread.
struct SimSnapshot {
  MotorCounts counts{};
  BarrettJoints joints;
  Eigen::Vector3d object = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kBarrettFingers> tips_mm{};  // BarrettSim::TipInHandMm
};

struct SimSummary {
  long long commands = 0, errors = 0, hangups = 0, frames = 0;
  bool lifted = false;
  double object_rise_m = 0;  // object height at the end minus at the start
};

// Ties the pieces together: the pseudo-terminal (transport), the firmware's
// line handling (echo, backspace, a short buffer, input held during a
// motion), its command interpreter, the lift-on-grasp scenario, and the log.
class BarrettSerialServer {
 public:
  BarrettSerialServer(BarrettSim* sim, const SimServerOptions& options);
  ~BarrettSerialServer();
  const std::string& pty_path() const;
  // Runs until the duration ends, `stop` turns true, or (with exit_on_hangup) the host hangs up.
  SimSummary Run(const std::atomic<bool>& stop);
  SimSnapshot Snapshot() const;

 private:
  void OnByte(char c);
  void Execute(const std::string& line);
  void FinishMotion();
  void OnHangup();
  void Step(double elapsed, double* next_log, double* next_frame);
  void LogState(double wall);
  void LogEvent(nlohmann::ordered_json event);

  mutable std::mutex mutex_;  // the simulation, between Run() and Snapshot()
  BarrettSim* sim_;
  SimServerOptions options_;
  std::unique_ptr<internal::PseudoTerminal> line_out_;
  std::unique_ptr<internal::BarrettFirmware> firmware_;
  std::unique_ptr<internal::LiftOnGrasp> lift_;
  std::string line_;   // the command being typed
  bool busy_ = false;  // a motion command awaits its end
  std::array<bool, kBarrettMotors> busy_motors_{};
  std::string busy_line_;
  std::string pending_input_;  // bytes that came while busy
  bool host_ = false;          // a host has the line open
  double sim_start_ = 0;       // the simulation's time when Run began
  std::ofstream log_;
  SimSummary summary_;
};

}  // namespace handpose
