#include "handpose/barrett/barrett_protocol.h"

#include <cctype>

#include "handpose/core/error.h"

namespace handpose {

std::string DescribeBarrettError(int code) {
  if (code == 0) return "no error";
  static const std::pair<int, const char*> kNames[] = {
      {kErrUnknownCommand, "unknown command"},
      {kErrBadPrefix, "bad motor prefix"},
      {kErrBadArgument, "bad argument"},
      {kErrOutOfRange, "out of range"},
      {kErrNotInitialised, "hand not initialised (HI first)"},
      {kErrUnknownProperty, "unknown property"},
      {kErrStalled, "motor stalled"},
  };
  std::string out;
  int rest = code;
  for (const auto& [bit, name] : kNames) {
    if (code & bit) {
      if (!out.empty()) out += "; ";
      out += name;
      rest &= ~bit;
    }
  }
  if (rest != 0)
    out += (out.empty() ? "" : "; ") + std::string("unknown error bits ") + std::to_string(rest);
  return out;
}

const char* BarrettMotorPrefix(int motor) {
  static const char* kPrefix[kBarrettMotors] = {"1", "2", "3", "S"};
  HANDPOSE_CHECK(motor >= 0 && motor < kBarrettMotors);
  return kPrefix[motor];
}

std::string BarrettPrefix(const std::array<bool, kBarrettMotors>& m) {
  if (m[0] && m[1] && m[2] && m[3]) return "";
  if (m[0] && m[1] && m[2] && !m[3]) return "G";
  std::string out;
  for (int i = 0; i < kBarrettMotors; ++i)
    if (m[i]) out += BarrettMotorPrefix(i);
  return out;
}

std::optional<BarrettCommand> ParseBarrettCommand(std::string_view line, int* error) {
  *error = kErrNone;
  std::vector<std::string> words;
  std::string word;
  for (const char c : line) {
    // Line noise (control bytes, NUL, non-ASCII) is no command the firmware knows.
    if ((c < 0x20 && c != '\t') || static_cast<unsigned char>(c) > 0x7e) {
      *error = kErrUnknownCommand;
      return std::nullopt;
    }
    if (c == ' ' || c == '\t') {
      if (!word.empty()) words.push_back(word), word.clear();
    } else {
      word += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
  }
  if (!word.empty()) words.push_back(word);
  if (words.empty()) {
    *error = kErrUnknownCommand;
    return std::nullopt;
  }
  BarrettCommand cmd;
  const std::string& head = words[0];
  // The verbs this hand knows; whatever precedes one is the motor prefix.
  static const char* kVerbs[] = {"HOME", "FGET", "FSET", "HI", "IC", "IO", "C", "O", "M", "T"};
  for (const char* verb : kVerbs) {
    const std::string v = verb;
    if (head.size() >= v.size() && head.compare(head.size() - v.size(), v.size(), v) == 0) {
      cmd.verb = v;
      break;
    }
  }
  if (cmd.verb.empty()) {
    *error = kErrUnknownCommand;
    return std::nullopt;
  }
  const std::string prefix = head.substr(0, head.size() - cmd.verb.size());
  if (!prefix.empty()) {
    cmd.prefixed = true;
    cmd.motors = {false, false, false, false};
    for (const char c : prefix) {
      switch (c) {
        case '1':
          cmd.motors[kF1] = true;
          break;
        case '2':
          cmd.motors[kF2] = true;
          break;
        case '3':
          cmd.motors[kF3] = true;
          break;
        case 'S':
          cmd.motors[kSpread] = true;
          break;
        case 'G':
          cmd.motors[kF1] = cmd.motors[kF2] = cmd.motors[kF3] = true;
          break;
        default:
          // "XM" is a bad prefix; "HELLO" is not a command at all.
          *error = std::isdigit(static_cast<unsigned char>(c)) || prefix.size() == 1
                       ? kErrBadPrefix
                       : kErrUnknownCommand;
          return std::nullopt;
      }
    }
  }
  cmd.args.assign(words.begin() + 1, words.end());
  return cmd;
}

}  // namespace handpose
