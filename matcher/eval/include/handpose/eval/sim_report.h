// After a run of handmatch into handrobot-sim: how closely the simulated motors
// followed the targets the matcher sent, and a PNG strip of the input frames
// above the simulated hand at the same moments.
#pragma once

#include <string>

namespace handpose {

struct ReportOptions {
  std::string log_path;       // handrobot-sim --log
  std::string estimate_path;  // handmatch run --out (.jsonl, with its "robot" fields)
  std::string cam0, cam1;     // the input videos
  std::string frames_dir;     // handrobot-sim --frames
  std::string truth_path;    // optional: the clip's ground_truth.jsonl (the operator's true angles)
  std::string mapping_path;  // the run's mapping: which human finger drives F1, F2, F3
  std::string strip_path;    // PNG to write
  int columns = 6;
};

// Writes the strip; returns the summary (a few lines). Throws InputError.
std::string WriteSimReport(const ReportOptions& options);

}  // namespace handpose
