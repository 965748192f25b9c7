#include "handpose/robot/barrett_serial_link.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "handpose/core/error.h"
#include "handpose/core/log.h"

namespace handpose {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (const char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else if (c != '\r') {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

void BarrettLinkOptions::Check() const {
  if (device.empty()) throw InputError("--robot", "barrett: needs a serial device");
  if (!SerialPort::ValidBaud(baud)) {
    throw InputError("--baud", fmt::format("{} is not a standard rate (1200 to 230400)", baud));
  }
  if (deadband_counts < 0 || max_step_counts < 1 || !(reply_timeout_s > 0) || !(retry_s > 0) ||
      !(keepalive_s > 0) || !(read_back_s >= 0)) {
    throw InputError("barrett link", "deadband >= 0, step >= 1, timeouts > 0");
  }
}

BarrettReply BarrettSerialLink::Exchange(SerialPort* port, const std::string& command,
                                         double timeout_s) {
  port->Write(command + "\r", 1.0);
  const std::string text = port->ReadUntil(kBarrettPrompt, timeout_s);
  std::vector<std::string> lines = SplitLines(text.substr(0, text.size() - kBarrettPrompt.size()));
  if (lines.empty() || lines.front() != command) {
    throw LinkError(
        fmt::format("'{}' was not echoed (got '{}')", command, lines.empty() ? "" : lines.front()));
  }
  BarrettReply reply;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].rfind("ERR ", 0) == 0) {
      reply.error |= std::atoi(lines[i].c_str() + 4);
    } else {
      reply.lines.push_back(lines[i]);
    }
  }
  return reply;
}

BarrettSerialLink::BarrettSerialLink(const BarrettLinkOptions& options) : options_(options) {
  options_.Check();
  worker_ = std::thread([this] { Worker(); });
}

BarrettSerialLink::~BarrettSerialLink() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void BarrettSerialLink::Publish(const RobotFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++published_;
    if (fresh_) ++superseded_;
    target_ = frame.command.counts;
    have_target_ = fresh_ = true;
  }
  wake_.notify_one();
}

bool BarrettSerialLink::TakeReconnected(MotorCounts* actual) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!reconnected_) return false;
  reconnected_ = false;
  *actual = actual_;
  return true;
}

void BarrettSerialLink::Report(const std::string& line) {
  LogInfo("robot {}: {}", options_.device, line);
}

void BarrettSerialLink::Send(const std::string& command) {
  const auto start = Clock::now();
  BarrettReply reply = Exchange(&port_, command, options_.reply_timeout_s);
  if ((reply.error & kErrNotInitialised) && options_.initialise && command != "HI") {
    // The hand was restarted behind the line (power cycle): initialise it again.
    Report("the hand lost its initialisation; sending HI");
    Send("HI");
    reply = Exchange(&port_, command, options_.reply_timeout_s);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++commands_;
    if (reply.error != kErrNone) {
      ++errors_;
      last_error_ =
          fmt::format("'{}': ERR {} ({})", command, reply.error, DescribeBarrettError(reply.error));
    }
  }
  if (reply.error != kErrNone) Report(last_error_);
  // Pace to the line: the command, its echo and the prompt at 10 bits a byte.
  const double bytes = 2.0 * (command.size() + 2) + kBarrettPrompt.size();
  const auto budget = std::chrono::duration<double>(bytes * 10.0 / options_.baud);
  const auto spent = Clock::now() - start;
  if (spent < budget) std::this_thread::sleep_for(budget - spent);
}

MotorCounts BarrettSerialLink::ReadPositions() {
  const BarrettReply reply = Exchange(&port_, "FGET P", 2.0);
  MotorCounts actual{};
  std::istringstream in(reply.lines.empty() ? "" : reply.lines.front());
  for (int& c : actual) in >> c;
  if (!in || reply.error != kErrNone)
    throw LinkError(options_.device + ": cannot read the motor positions");
  std::lock_guard<std::mutex> lock(mutex_);
  ++commands_;
  actual_ = actual;
  read_at_ = Clock::now();
  return actual;
}

bool BarrettSerialLink::Positions(MotorCounts* actual) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ever_connected_) return false;
  *actual = actual_;
  return true;
}

bool BarrettSerialLink::Connect() {
  try {
    port_.Open(options_.device, options_.baud);
    // The hand greets a new host with a banner and a prompt: let it arrive, drop
    // it, and start from a prompt of our own.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    port_.DiscardInput();
    port_.Write("\r", 1.0);
    port_.ReadUntil(kBarrettPrompt, 2.0);
    if (options_.initialise && !ever_connected_) Send("HI");
    if (options_.home && !ever_connected_) Send("GHOME");
    const MotorCounts actual = ReadPositions();
    std::lock_guard<std::mutex> lock(mutex_);
    sent_ = actual;
    reconnected_ = true;
    ever_connected_ = true;
    connected_ = true;
    return true;
  } catch (const LinkError& e) {
    port_.Close();
    std::lock_guard<std::mutex> lock(mutex_);
    last_error_ = e.what();
    return false;
  }
}

bool BarrettSerialLink::SendMoves(const MotorCounts& target) {
  const auto wanted = [&](int m) {
    return std::abs(target[m] - sent_[m]) > options_.deadband_counts;
  };
  std::array<bool, kBarrettMotors> done{};
  // Fingers going the same way move together: one step command (IC/IO with the
  // group's prefix) moves them at once, where M would take one motor at a time.
  for (const int dir : {1, -1}) {
    std::array<bool, kBarrettMotors> group{};
    int members = 0, step = options_.max_step_counts;
    for (int m = 0; m < kBarrettFingers; ++m) {
      if (wanted(m) && (target[m] - sent_[m]) * dir > 0) {
        group[m] = true;
        ++members;
        step = std::min(step, std::abs(target[m] - sent_[m]));
      }
    }
    if (members < 2) continue;
    Send(fmt::format("{}{} {}", BarrettPrefix(group), dir > 0 ? "IC" : "IO", step));
    for (int m = 0; m < kBarrettFingers; ++m) {
      if (group[m]) sent_[m] += dir * step, done[m] = true;
    }
  }
  // The rest, one motor at a time, in steps so that none holds the line long.
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (done[m] || !wanted(m)) continue;
    const int next = sent_[m] + std::clamp(target[m] - sent_[m], -options_.max_step_counts,
                                           options_.max_step_counts);
    Send(fmt::format("{}M {}", BarrettMotorPrefix(m), next));
    sent_[m] = next;
  }
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (wanted(m)) return true;
  }
  return false;
}

void BarrettSerialLink::Worker() {
  bool reported_down = false;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (stop_) break;
    }
    if (!connected_) {
      if (Connect()) {
        Report(reported_down ? "link back" : "connected");
        reported_down = false;
      } else {
        if (!reported_down) {
          std::string error;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            error = last_error_;
          }
          Report(fmt::format("link down ({}); retrying every {:.1f} s", error, options_.retry_s));
          reported_down = true;
        }
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(options_.retry_s),
                       [&] { return stop_; });
        continue;
      }
    }
    MotorCounts target;
    bool idle = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const double wait_s = options_.read_back_s > 0
                                ? std::min(options_.keepalive_s, options_.read_back_s)
                                : options_.keepalive_s;
      const bool woken = wake_.wait_for(lock, std::chrono::duration<double>(wait_s),
                                        [&] { return stop_ || fresh_ || short_of_target_; });
      if (stop_) break;
      idle = !woken;
      target = target_;
      fresh_ = false;
    }
    try {
      if (idle) {
        // Nothing to send for a while: ask where the motors are, so a line that
        // died while idle is noticed now and not at the next move.
        ReadPositions();
        continue;
      }
      const bool short_of_target = SendMoves(target);
      if (options_.read_back_s > 0 &&
          Clock::now() - read_at_ >= std::chrono::duration<double>(options_.read_back_s)) {
        ReadPositions();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      short_of_target_ = short_of_target;
    } catch (const LinkError& e) {
      port_.Close();
      connected_ = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++drops_;
        last_error_ = e.what();
        fresh_ = have_target_;  // resend the newest target once back
      }
      Report(fmt::format("link lost ({}); the estimator goes on, retrying every {:.1f} s", e.what(),
                         options_.retry_s));
      reported_down = true;
    }
  }
}

bool BarrettSerialLink::ok() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ever_connected_;
}

std::string BarrettSerialLink::Summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fmt::format(
      "robot barrett {}: {} targets, {} commands sent, {} replaced by newer ones unsent, {} "
      "errors, {} "
      "link drops{}",
      options_.device, published_, commands_, superseded_, errors_, drops_,
      connected_ ? "" : fmt::format(" (not connected: {})", last_error_));
}

}  // namespace handpose
