// handrobot-sim's serial side: a pseudo-terminal that speaks the BH8
// supervisory protocol (barrett_protocol.h) to whatever opens it, while a
// BarrettSim steps in real time. Motion commands answer with the prompt when
// the motion ends (reached or stalled), as the hand's firmware does.
#pragma once

#include <atomic>
#include <fstream>
#include <mutex>
#include <string>

#include "handpose/barrett/barrett_protocol.h"
#include "handpose/robot_sim/barrett_sim.h"

namespace handpose {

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

class BarrettSerialServer {
 public:
  BarrettSerialServer(BarrettSim* sim, const SimServerOptions& options);
  ~BarrettSerialServer();
  const std::string& pty_path() const { return pty_path_; }
  // Runs until the duration ends, `stop` turns true, or (with exit_on_hangup) the host hangs up.
  SimSummary Run(const std::atomic<bool>& stop);
  SimSnapshot Snapshot() const;

 private:
  void OnByte(char c);
  void Execute(const std::string& line);
  void FinishMotion();
  void Reply(const std::string& text);
  void Log(double wall);
  void Event(const std::string& json_fields);

  mutable std::mutex mutex_;  // the simulation, between Run() and Snapshot()
  BarrettSim* sim_;
  SimServerOptions options_;
  int master_ = -1;
  std::string pty_path_;
  std::string line_;
  bool initialised_ = false;
  bool busy_ = false;  // a motion command awaits its end
  std::array<bool, kBarrettMotors> busy_motors_{};
  std::string busy_line_;
  std::string pending_input_;  // bytes that came while busy
  bool host_ = false;          // a host has the line open
  int default_step_ = 1000;    // FSET DS
  int default_position_ = 0;   // FSET DP
  std::ofstream log_;
  SimSummary summary_;
  double grip_since_ = -1;  // sim time the object has been gripped since (< 0: not)
};

}  // namespace handpose
