#include "barrett_firmware.h"

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <cstdlib>

namespace handpose::internal {
namespace {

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

FirmwareReply Error(int error) {
  FirmwareReply r;
  r.error = error;
  return r;
}

}  // namespace

FirmwareReply BarrettFirmware::Execute(const std::string& line) {
  int error = kErrNone;
  const auto cmd = ParseBarrettCommand(line, &error);
  if (!cmd) return Error(error);
  const std::string& v = cmd->verb;
  if (v == "FGET" || v == "FSET") return Property(*cmd);
  if (v == "T") {
    sim_->Release(cmd->motors);
    return {};
  }
  return Motion(*cmd);
}

FirmwareReply BarrettFirmware::Property(const BarrettCommand& cmd) {
  if (cmd.args.empty()) return Error(kErrBadArgument);
  const std::string& prop = cmd.args[0];
  if (cmd.verb == "FGET") {
    if (cmd.args.size() != 1) return Error(kErrBadArgument);
    std::string values;
    for (int m = 0; m < kBarrettMotors; ++m) {
      if (!cmd.motors[m]) continue;
      int value;
      if (prop == "P") {
        value = sim_->Counts()[m];
      } else if (prop == "DS") {
        value = default_step_;
      } else if (prop == "DP") {
        value = default_position_;
      } else {
        return Error(kErrUnknownProperty);
      }
      if (!values.empty()) values += ' ';
      values += std::to_string(value);
    }
    FirmwareReply r;
    r.text = values + "\r\n";
    return r;
  }
  int value;
  if (cmd.args.size() != 2 || !ParseInt(cmd.args[1], &value)) return Error(kErrBadArgument);
  if (prop != "DS" && prop != "DP")
    return Error(prop == "P" ? kErrBadArgument : kErrUnknownProperty);
  // A step moves at least a count, a default position is one the motors reach.
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (cmd.motors[m] && (value < (prop == "DS" ? 1 : 0) || value > sim_->spec().MaxCounts(m))) {
      return Error(kErrOutOfRange);
    }
  }
  (prop == "DS" ? default_step_ : default_position_) = value;
  return {};
}

FirmwareReply BarrettFirmware::Motion(const BarrettCommand& cmd) {
  const std::string& v = cmd.verb;
  if (v != "HI" && !initialised_) return Error(kErrNotInitialised);
  const auto int_arg = [&](int fallback, int* out) {
    if (cmd.args.empty()) return *out = fallback, true;
    return cmd.args.size() == 1 && ParseInt(cmd.args[0], out);
  };
  MotorCounts target = sim_->Counts();
  const BarrettSpec& spec = sim_->spec();
  for (int m = 0; m < kBarrettMotors; ++m) {
    if (!cmd.motors[m]) continue;
    int arg = 0;
    if (v == "HI" || v == "HOME" || v == "O") {
      if (!cmd.args.empty()) return Error(kErrBadArgument);
      target[m] = 0;
    } else if (v == "C") {
      if (!cmd.args.empty()) return Error(kErrBadArgument);
      target[m] = spec.MaxCounts(m);
    } else if (v == "M") {
      if (!int_arg(default_position_, &arg)) return Error(kErrBadArgument);
      if (arg < 0 || arg > spec.MaxCounts(m)) return Error(kErrOutOfRange);
      target[m] = arg;
    } else if (v == "IC" || v == "IO") {
      if (!int_arg(default_step_, &arg)) return Error(kErrBadArgument);
      if (arg < 0 || arg > spec.MaxCounts(m)) return Error(kErrOutOfRange);
      target[m] = std::clamp(target[m] + (v == "IC" ? arg : -arg), 0, spec.MaxCounts(m));
    } else {
      return Error(kErrUnknownCommand);
    }
  }
  if (v == "HI") initialised_ = true;
  sim_->Move(cmd.motors, target);
  FirmwareReply r;
  r.motion = true;
  r.motors = cmd.motors;
  return r;
}

}  // namespace handpose::internal
