// Errors in tiers (as in COLMAP), each with its exit code (docs/exit-codes.md):
//  - a broken invariant is a bug: HANDPOSE_CHECK prints the condition and place
//    and exits with kInternal;
//  - bad input (a file, a flag, a frame) throws InputError naming the source and
//    the problem: kBadInput;
//  - the machine failing us (a full disk, no display, no pseudo-terminal, no GL
//    context, out of memory) throws EnvironmentError: kEnvironment;
//  - the command-line tools turn each into one line on stderr and its exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace handpose {

// The exit codes of every handpose tool (handdb, handmatch, handrobot-sim).
enum ExitCode : int {
  kExitOk = 0,
  kExitDifferences = 1,       // a check ran and found differences (diff, verify, eval bounds)
  kExitBadInput = 2,          // InputError, and command-line errors
  kExitEnvironment = 3,       // EnvironmentError: disk, display, device, memory
  kExitRobotUnreachable = 4,  // the estimate is complete, a robot asked for was never reached
  kExitInternal = 70,         // a bug: a failed check or an unexpected exception
  kExitInterrupted = 130,     // stopped by a signal before the work was complete
};

// Bad input from outside the program. what() is "<source>: <problem>", one line.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source, const std::string& problem)
      : std::runtime_error(source.empty() ? problem : source + ": " + problem) {}
};

// The environment failed: what() is "<resource>: <problem>", one line.
class EnvironmentError : public std::runtime_error {
 public:
  EnvironmentError(const std::string& resource, const std::string& problem)
      : std::runtime_error(resource.empty() ? problem : resource + ": " + problem) {}
};

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line);

}  // namespace handpose

// Always on, also in Release: the cost is a branch, and a silent broken
// invariant in a 770k-entry database build costs far more.
#define HANDPOSE_CHECK(condition) \
  ((condition) ? (void)0 : ::handpose::CheckFailed(#condition, __FILE__, __LINE__))
