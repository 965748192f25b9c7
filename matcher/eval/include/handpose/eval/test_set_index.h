// The index of a test set written by handdb testset: its testset.json's
// clips, checked, for the tools that run over them (handmatch eval, the
// benchmarks).
#pragma once

#include <string>
#include <vector>

namespace handpose {

struct TestSetClip {
  std::string dir;                      // the clip's folder, inside the test set's
  std::string set, subject, condition;  // its pose set, subject and recording condition
  int background_frames = 10;           // hand-free frames at the clip's start
};

// testset_dir/testset.json's clips, in its order. Throws InputError naming the
// file when it cannot be read, is not a test set index, has no clip, or has a
// clip without its folder.
std::vector<TestSetClip> ReadTestSetIndex(const std::string& testset_dir);

}  // namespace handpose
