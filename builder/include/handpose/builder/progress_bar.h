// Progress of long work on stderr: a bar with rate and ETA redrawn in place on a
// terminal, a plain line every 10 seconds otherwise (logs, CI).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace handpose {

class ProgressBar {
 public:
  // `done` is where the work starts (a resumed build); the rate counts from there.
  ProgressBar(uint64_t total, std::string unit, uint64_t done = 0, std::FILE* out = stderr);
  void Update(uint64_t done);  // cheap to call often: draws at most 5 times a second
  void Finish();               // the final line

 private:
  void Draw(uint64_t done, bool final);
  uint64_t total_, start_done_;
  std::string unit_;
  std::FILE* out_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  uint64_t last_done_ = 0;
};

}  // namespace handpose
