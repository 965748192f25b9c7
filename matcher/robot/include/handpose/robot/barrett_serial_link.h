// The Barrett BH8 over its serial line. Publish() only leaves the newest target
// in a mailbox; a worker thread owns the line: it connects (and reconnects after
// a drop, every retry_s), initialises the hand (HI), and sends moves for the
// motors whose target moved (IC/IO steps for fingers moving together, M with
// the motor prefix otherwise), one command at a time, each waiting for its echo
// and prompt and paced to what the line's baud rate carries. Targets that arrive while a command
// runs replace each other: the hand always goes to the newest.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "handpose/barrett/barrett_protocol.h"
#include "handpose/robot/robot_output.h"
#include "handpose/robot/serial_port.h"

namespace handpose {

struct BarrettLinkOptions {
  std::string device;
  int baud = 9600;
  bool initialise = true;    // HI on the first connection (and when the hand lost it)
  bool home = true;          // then GHOME: the fingers to their home, open position
  int deadband_counts = 60;  // a motor is sent a move only when its target moved this far
  // A move command blocks the line until the motion ends, so one finger's long
  // move would make the others wait: moves are cut into steps of at most this
  // many counts. Fingers moving the same way step together (IC/IO with their
  // prefix); the others take turns with M.
  int max_step_counts = 1500;
  double reply_timeout_s = 5.0;  // a motion command may take this long (a full close is ~1 s)
  double retry_s = 1.0;          // reconnect attempts after a drop
  double keepalive_s = 0.5;      // idle this long: query the positions (notices a dead line)
  // > 0: also read the positions back (FGET P) at least this often while moving,
  // for Positions() (a ROS joint state); 0: only when idle.
  double read_back_s = 0;
  void Check() const;  // throws InputError
};

// One exchange's outcome, for tests and the log.
struct BarrettReply {
  std::vector<std::string> lines;  // between the echo and the prompt, ERR line excluded
  int error = kErrNone;            // from "ERR n"
};

class BarrettSerialLink : public RobotOutput {
 public:
  explicit BarrettSerialLink(const BarrettLinkOptions& options);
  ~BarrettSerialLink() override;  // stops the worker; the hand holds where it is

  void Publish(const RobotFrame& frame) override;
  std::string Summary() const override;

  bool connected() const { return connected_; }
  bool ok() const override;  // false: never reached the hand
  // True once after each (re)connection, with the motor positions read back
  // then: the caller's safety guard moves on from there.
  bool TakeReconnected(MotorCounts* actual);
  // The motor positions last read back from the hand (at connection, when idle,
  // every read_back_s); false before the first.
  bool Positions(MotorCounts* actual) const;

  // One command on an open port, the way the worker sends it: write, check the
  // echo, collect the reply, decode ERR. Throws LinkError.
  static BarrettReply Exchange(SerialPort* port, const std::string& command, double timeout_s);

 private:
  void Worker();
  bool Connect();
  // Sends one round of steps towards `target`; true when motors are still short of it.
  bool SendMoves(const MotorCounts& target);
  MotorCounts ReadPositions();  // FGET P; throws LinkError
  void Send(const std::string& command);
  void Report(const std::string& line);

  BarrettLinkOptions options_;
  SerialPort port_;
  std::thread worker_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool have_target_ = false, fresh_ = false;
  MotorCounts target_{};
  std::atomic<bool> connected_{false};
  bool reconnected_ = false;
  MotorCounts actual_{};  // read back last
  std::chrono::steady_clock::time_point read_at_;
  bool ever_connected_ = false;
  bool short_of_target_ = false;
  MotorCounts sent_{};
  // Counters (under mutex_).
  long long published_ = 0, commands_ = 0, errors_ = 0, drops_ = 0, superseded_ = 0;
  std::string last_error_;
};

}  // namespace handpose
