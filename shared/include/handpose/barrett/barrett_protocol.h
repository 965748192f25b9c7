// The BH8 supervisory serial protocol, as text: what a command line is made of,
// and what the hand's error numbers mean. The driver (matcher) writes these
// lines and the simulator (handrobot-sim) reads them, through this one parser.
//
// On the wire (docs/robot.md): the host sends a line ending in a carriage return;
// the hand echoes it, answers with zero or more lines, then `ERR n` if the
// command failed, then the prompt "=> ". A command is an optional motor prefix
// (any of 1, 2, 3, S; G = 123; none = all four), a verb and space-separated
// arguments: `HI`, `GHOME`, `GC`, `1M 5000`, `SIO 100`, `FGET P`, `T`.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "handpose/barrett/barrett_hand.h"

namespace handpose {

inline constexpr std::string_view kBarrettPrompt = "=> ";

// Error numbers in `ERR n` replies. Bit values, as the firmware reports them, so
// one reply can carry several.
enum BarrettError : int {
  kErrNone = 0,
  kErrUnknownCommand = 1,
  kErrBadPrefix = 2,        // a prefix character other than 1, 2, 3, S, G
  kErrBadArgument = 4,      // missing, not a number, or too many
  kErrOutOfRange = 8,       // a position or step beyond the motor's range
  kErrNotInitialised = 16,  // motion before HI
  kErrUnknownProperty = 32,
  kErrStalled = 64,  // a motor stopped short of its target (not blocked: it just failed)
};
// "unknown command; out of range" for a code; "no error" for 0.
std::string DescribeBarrettError(int code);

struct BarrettCommand {
  std::array<bool, kBarrettMotors> motors{true, true, true, true};  // which motors it acts on
  bool prefixed = false;  // false: no prefix was given (all motors)
  std::string verb;       // upper case: HI, HOME, C, O, M, IC, IO, T, FGET, FSET, ...
  std::vector<std::string> args;
};

// Parses one command line (without its carriage return). Returns the error code
// of a malformed line in *error (kErrBadPrefix, kErrUnknownCommand) and nullopt.
std::optional<BarrettCommand> ParseBarrettCommand(std::string_view line, int* error);

// The prefix for a set of motors: "" for all four, "G" for the three fingers.
std::string BarrettPrefix(const std::array<bool, kBarrettMotors>& motors);
// The prefix of one motor: "1", "2", "3" or "S".
const char* BarrettMotorPrefix(int motor);

}  // namespace handpose
