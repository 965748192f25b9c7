#include "handpose/robot_sim/barrett_serial_server.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"

namespace handpose {
namespace {

constexpr const char* kBanner = "Barrett Technology BH8-262 hand (handrobot-sim)";
constexpr size_t kMaxLine = 80;

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A command line as a JSON string for the log; line noise is not UTF-8, so
// invalid bytes become U+FFFD instead of an exception.
std::string JsonString(const std::string& text) {
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool ParseInt(const std::string& s, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  // The whole word: "100<NUL>junk" is not 100.
  if (end == s.c_str() || end != s.c_str() + s.size() || errno != 0 || v < -1000000 ||
      v > 1000000) {
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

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
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    throw EnvironmentError("/dev/ptmx",
                           fmt::format("cannot open a pseudo-terminal: {}", std::strerror(errno)));
  }
  pty_path_ = ptsname(master_);
  // Raw line discipline on the pair (on Linux the master's settings are the
  // slave's): no echo, no CR/LF translation, so every byte is the protocol's.
  termios tio{};
  tcgetattr(master_, &tio);
  cfmakeraw(&tio);
  tcsetattr(master_, TCSANOW, &tio);
  if (!options_.link_path.empty()) {
    std::error_code ec;
    std::filesystem::remove(options_.link_path, ec);
    std::filesystem::create_symlink(pty_path_, options_.link_path, ec);
    if (ec) throw InputError(options_.link_path, "cannot create the link: " + ec.message());
  }
  if (!options_.log_path.empty()) {
    log_.open(options_.log_path);
    if (!log_) throw InputError(options_.log_path, "cannot write the log");
  }
}

BarrettSerialServer::~BarrettSerialServer() {
  if (!options_.link_path.empty()) {
    std::error_code ec;
    std::filesystem::remove(options_.link_path, ec);
  }
  if (master_ >= 0) close(master_);
}

void BarrettSerialServer::Reply(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(master_, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    } else {
      return;  // the host went away; the hangup is noticed by the main loop
    }
  }
}

void BarrettSerialServer::Event(const std::string& fields) {
  if (log_)
    log_ << fmt::format("{{\"t\":{:.4f},\"wall\":{:.4f},{}}}\n", sim_->time(), UnixSeconds(),
                        fields);
}

void BarrettSerialServer::Log(double wall) {
  if (!log_) return;
  const MotorCounts c = sim_->Counts();
  const BarrettJoints j = sim_->Joints();
  const Eigen::Vector3d o = sim_->ObjectPosition();
  const auto touch = sim_->FingerContacts();
  log_ << fmt::format(
      "{{\"t\":{:.4f},\"wall\":{:.4f},\"counts\":[{},{},{},{}],\"targets\":[{},{},{},{}],"
      "\"joints_deg\":{{\"spread\":{:.2f},\"f1_inner\":{:.2f},\"f1_outer\":{:.2f},"
      "\"f2_inner\":{:.2f},\"f2_outer\":{:.2f},\"f3_inner\":{:.2f},\"f3_outer\":{:.2f}}},"
      "\"object\":[{:.4f},{:.4f},{:.4f}],\"contacts\":[{},{},{}],\"hand_z\":{:.4f}}}\n",
      sim_->time(), wall, c[0], c[1], c[2], c[3], sim_->motor(0).target, sim_->motor(1).target,
      sim_->motor(2).target, sim_->motor(3).target, j.spread_deg, j.fingers[0].inner_deg,
      j.fingers[0].outer_deg, j.fingers[1].inner_deg, j.fingers[1].outer_deg,
      j.fingers[2].inner_deg, j.fingers[2].outer_deg, o.x(), o.y(), o.z(), touch[0], touch[1],
      touch[2], sim_->hand_height());
}

void BarrettSerialServer::OnByte(char c) {
  if (busy_) {
    pending_input_ += c;  // the firmware reads the next command after the prompt
    return;
  }
  if (c == '\n') return;
  if (c == '\r') {
    Reply("\r\n");
    const std::string line = line_;
    line_.clear();
    Execute(line);
    return;
  }
  if (c == '\b' || c == 0x7f) {
    if (!line_.empty()) line_.pop_back(), Reply("\b \b");
    return;
  }
  // The firmware's line buffer is short: what does not fit is dropped, not
  // echoed, and the line fails as an unknown command.
  if (line_.size() >= kMaxLine) return;
  line_ += c;
  Reply(std::string(1, c));  // echo as typed
}

void BarrettSerialServer::Execute(const std::string& line) {
  if (line.find_first_not_of(" \t") == std::string::npos) {
    Reply(std::string(kBarrettPrompt));
    return;
  }
  ++summary_.commands;
  int error = kErrNone;
  std::string answer;
  const auto cmd = ParseBarrettCommand(line, &error);
  const auto finish = [&](int err) {
    if (err != kErrNone) {
      ++summary_.errors;
      answer += fmt::format("ERR {}\r\n", err);
    }
    Event(fmt::format("\"event\":\"command\",\"line\":{},\"error\":{}", JsonString(line), err));
    Reply(answer + std::string(kBarrettPrompt));
  };
  if (!cmd) return finish(error);
  const std::string& v = cmd->verb;
  const auto int_arg = [&](int fallback, int* out) {
    if (cmd->args.empty()) return *out = fallback, true;
    return cmd->args.size() == 1 && ParseInt(cmd->args[0], out);
  };
  if (v == "FGET" || v == "FSET") {
    if (cmd->args.empty()) return finish(kErrBadArgument);
    const std::string& prop = cmd->args[0];
    if (v == "FGET") {
      if (cmd->args.size() != 1) return finish(kErrBadArgument);
      std::string values;
      for (int m = 0; m < kBarrettMotors; ++m) {
        if (!cmd->motors[m]) continue;
        int value;
        if (prop == "P") {
          value = sim_->Counts()[m];
        } else if (prop == "DS") {
          value = default_step_;
        } else if (prop == "DP") {
          value = default_position_;
        } else {
          return finish(kErrUnknownProperty);
        }
        if (!values.empty()) values += ' ';
        values += std::to_string(value);
      }
      answer = values + "\r\n";
      return finish(kErrNone);
    }
    int value;
    if (cmd->args.size() != 2 || !ParseInt(cmd->args[1], &value)) return finish(kErrBadArgument);
    if (prop != "DS" && prop != "DP") {
      return finish(prop == "P" ? kErrBadArgument : kErrUnknownProperty);
    }
    // A step moves at least a count, a default position is one the motors reach.
    for (int m = 0; m < kBarrettMotors; ++m) {
      if (cmd->motors[m] && (value < (prop == "DS" ? 1 : 0) || value > sim_->spec().MaxCounts(m))) {
        return finish(kErrOutOfRange);
      }
    }
    (prop == "DS" ? default_step_ : default_position_) = value;
    return finish(kErrNone);
  }
  if (v == "T") {
    sim_->Release(cmd->motors);
    return finish(kErrNone);
  }
  // Motion.
  if (v != "HI" && !initialised_) return finish(kErrNotInitialised);
  MotorCounts target = sim_->Counts();
  const BarrettSpec& spec = sim_->spec();
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (!cmd->motors[m]) continue;
    int arg = 0;
    if (v == "HI" || v == "HOME" || v == "O") {
      if (!cmd->args.empty()) return finish(kErrBadArgument);
      target[m] = 0;
    } else if (v == "C") {
      if (!cmd->args.empty()) return finish(kErrBadArgument);
      target[m] = spec.MaxCounts(m);
    } else if (v == "M") {
      if (!int_arg(default_position_, &arg)) return finish(kErrBadArgument);
      if (arg < 0 || arg > spec.MaxCounts(m)) return finish(kErrOutOfRange);
      target[m] = arg;
    } else if (v == "IC" || v == "IO") {
      if (!int_arg(default_step_, &arg)) return finish(kErrBadArgument);
      if (arg < 0 || arg > spec.MaxCounts(m)) return finish(kErrOutOfRange);
      target[m] = std::clamp(target[m] + (v == "IC" ? arg : -arg), 0, spec.MaxCounts(m));
    } else {
      return finish(kErrUnknownCommand);
    }
  }
  if (v == "HI") initialised_ = true;
  sim_->Move(cmd->motors, target);
  busy_ = true;
  busy_motors_ = cmd->motors;
  busy_line_ = line;
}

void BarrettSerialServer::FinishMotion() {
  busy_ = false;
  Event(fmt::format("\"event\":\"command\",\"line\":{},\"error\":0", JsonString(busy_line_)));
  Reply(std::string(kBarrettPrompt));
  // Bytes the host sent during the motion, as the firmware reads them now.
  const std::string input = std::move(pending_input_);
  pending_input_.clear();
  for (const char c : input) OnByte(c);
}

SimSnapshot BarrettSerialServer::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SimSnapshot s{sim_->Counts(), sim_->Joints(), sim_->ObjectPosition(), {}};
  for (int f = 0; f < kBarrettFingers; ++f) s.tips_mm[f] = sim_->TipInHandMm(f);
  return s;
}

SimSummary BarrettSerialServer::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double object_z0 = sim_->ObjectPosition().z();
  double next_log = 0, next_frame = 0;
  const double sim0 = sim_->time();
  Event(fmt::format("\"event\":\"start\",\"pty\":\"{}\"", pty_path_));
  char buf[256];
  while (!stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (options_.duration_s > 0 && elapsed >= options_.duration_s) break;
    // Real time: catch up with the wall clock, but never by more than 0.1 s at a
    // time (a stall of the process must not become a physics jump).
    const double behind = sim0 + elapsed - sim_->time();
    if (behind > 0) sim_->Advance(std::min(behind, 0.1));
    if (busy_ && !sim_->Moving(busy_motors_)) FinishMotion();
    if (options_.lift_on_grasp_m > 0 && !summary_.lifted) {
      // Held: the object pinched between F3 and one of F1, F2, with two finger
      // motors stopped blocked against it, for 0.3 s.
      const auto touch = sim_->FingerContacts();
      int stalled = 0;
      for (int f = 0; f < kBarrettFingers; ++f) stalled += sim_->motor(f).stalled ? 1 : 0;
      const bool gripping = stalled >= 2 && touch[kF3] && (touch[kF1] || touch[kF2]);
      grip_since_ = gripping ? (grip_since_ < 0 ? sim_->time() : grip_since_) : -1;
      if (grip_since_ >= 0 && sim_->time() - grip_since_ >= 0.3) {
        sim_->Lift(options_.lift_on_grasp_m, 1.0);
        summary_.lifted = true;
        Event("\"event\":\"lift\"");
      }
    }
    const double wall = UnixSeconds();
    if (elapsed >= next_log) {
      Log(wall);
      next_log += options_.log_every_s;
    }
    if (!options_.frames_dir.empty() && elapsed >= next_frame) {
      const std::string file = fmt::format("sim_{:06d}.png", summary_.frames++);
      WriteImage(options_.frames_dir + "/" + file,
                 sim_->Render(options_.frame_width, options_.frame_height));
      Event(fmt::format("\"event\":\"frame\",\"file\":\"{}\"", file));
      next_frame += options_.frame_every_s;
    }
    lock.unlock();
    pollfd p{master_, POLLIN, 0};
    poll(&p, 1, 1);
    lock.lock();
    if (p.revents & POLLIN) {
      const ssize_t n = read(master_, buf, sizeof(buf));
      if (n > 0) {
        if (!host_) {
          host_ = true;
          Event("\"event\":\"connect\"");
        }
        for (ssize_t i = 0; i < n; ++i) OnByte(buf[i]);
        continue;
      }
    }
    if (p.revents & POLLHUP) {
      if (host_) {
        // The host closed the line: stop where the hand is, forget the half-typed
        // command, and wait for the next host.
        host_ = false;
        sim_->Stop();
        busy_ = false;
        line_.clear();
        pending_input_.clear();
        ++summary_.hangups;
        Event("\"event\":\"hangup\"");
        if (options_.exit_on_hangup) break;
      }
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } else if (!host_ && (p.revents & POLLIN) == 0) {
      // Opened but silent so far: greet it as the hand greets at power-up.
      host_ = true;
      Event("\"event\":\"connect\"");
      Reply(fmt::format("{}\r\n{}", kBanner, kBarrettPrompt));
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  Log(UnixSeconds());
  summary_.object_rise_m = sim_->ObjectPosition().z() - object_z0;
  Event(fmt::format("\"event\":\"end\",\"object_rise_m\":{:.4f}", summary_.object_rise_m));
  return summary_;
}

}  // namespace handpose
