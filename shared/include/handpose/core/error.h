// Errors in three tiers (as in COLMAP):
//  - a broken invariant is a bug: HANDPOSE_CHECK aborts with the condition and place;
//  - bad input (a file, a flag, a frame) throws InputError naming the source and the problem;
//  - the command-line tools turn an InputError into one line on stderr and a non-zero exit.
#pragma once

#include <stdexcept>
#include <string>

namespace handpose {

// Bad input from outside the program. what() is "<source>: <problem>", one line.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source, const std::string& problem)
      : std::runtime_error(source.empty() ? problem : source + ": " + problem) {}
};

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line);

}  // namespace handpose

// Always on, also in Release: the cost is a branch, and a silent broken
// invariant in a 770k-entry database build costs far more.
#define HANDPOSE_CHECK(condition) \
  ((condition) ? (void)0 : ::handpose::CheckFailed(#condition, __FILE__, __LINE__))
