// A test set: two-camera clips (test_clip.h) over a grid of conditions — pose
// source x subject x recording condition — with an index file, testset.json,
// that `handmatch eval` reads. Keep a tuning set and a test set with different
// seeds: tune on the first, report on the second.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace handpose {

struct TestSetOptions {
  std::string out_dir;
  std::string mesh_path;
  std::string rig_path;
  uint64_t seed = 2;
  int frames = 60;  // frame pairs with the hand, per clip
  int background_frames = 10;
  // Pose sources (test_clip.h's Motion): "synergy", natural motion from a model
  // written apart from the database's prior (the headline: out of the prior);
  // "natural", the prior's own; "uniform", a stress set; "handfree": clips
  // without a hand, the lighting drifting and an object crossing, to count
  // false hands.
  std::vector<std::string> sets{"synergy", "natural", "uniform", "handfree"};
  std::vector<std::string> subjects{"base", "large", "small"};  // hand shapes and skin tones
  std::vector<std::string> conditions{"nominal", "placed", "noisy",  "clutter",
                                      "photo",   "shadow", "webcam", "sleeve"};
  void Check() const;  // throws InputError
};

// Renders every combination into out_dir/<set>-<subject>-<condition>/ and writes
// out_dir/testset.json. Returns the number of frame pairs with a hand.
int WriteTestSet(const TestSetOptions& options);

}  // namespace handpose
