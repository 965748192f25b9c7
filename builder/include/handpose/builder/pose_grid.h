// The set of poses a database is built from: a grid specification file (YAML,
// models/grids/*.yaml) of patterns, each either a grid (the product of linked
// stages of DOFs) or a seeded sample from the natural-pose prior. Any pose is
// found from its index alone, so a build can be split and resumed anywhere.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handpose/hand/hand_pose.h"

namespace handpose {

// The most poses a grid may yield unless told otherwise (handdb grid/build
// --max-poses): 100 million entries make a database of about 28 GB. The file
// format's own limit is 2^32 - 1.
inline constexpr uint64_t kDefaultMaxGridPoses = 100'000'000;

// One axis of a grid: DOFs that move together through the same stages.
struct GridAxis {
  std::vector<int> dofs;                    // DofTable() indices
  std::vector<std::vector<double>> values;  // values[k][stage] for dofs[k]
  size_t stages() const { return values.empty() ? 0 : values[0].size(); }
};

struct GridPattern {
  std::string name;
  int line = 0;                // where it starts in the file
  HandPose fixed;              // values of the DOFs no axis moves
  std::vector<GridAxis> axes;  // grid: the last axis varies fastest
  std::string sample;          // non-empty: a sample from this prior ("natural") instead of a grid
  uint64_t count = 0;          // sample size
  uint64_t seed = 0;
  double decoupling = 0;  // natural samples: SampleNaturalPose's

  uint64_t size() const;
  HandPose PoseAt(uint64_t local_index) const;
};

class PoseGrid {
 public:
  // Throws InputError naming the file and line: unknown DOF, empty or inverted
  // range, a value outside the DOF's range, linked lists of different lengths, a
  // pattern with zero poses, more than `max_poses` poses in all, an unknown key.
  static PoseGrid Parse(const std::string& yaml_text, const std::string& source,
                        uint64_t max_poses = kDefaultMaxGridPoses);
  static PoseGrid Load(const std::string& path, uint64_t max_poses = kDefaultMaxGridPoses);

  uint64_t size() const { return total_; }
  HandPose PoseAt(uint64_t index) const;
  const std::vector<GridPattern>& patterns() const { return patterns_; }
  const std::string& text() const { return text_; }  // the file as read (stored in databases)

 private:
  std::vector<GridPattern> patterns_;
  std::vector<uint64_t> first_;  // first global index of each pattern
  uint64_t total_ = 0;
  std::string text_;
};

}  // namespace handpose
