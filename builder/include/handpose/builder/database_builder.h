// Builds a pose database: every pose of a grid is posed, rendered from both
// cameras with OSMesa and turned into features by the shared FeatureExtractor, in
// parallel (TBB, one OSMesa context per worker thread) and written in grid order.
//
// Completed blocks go to "<out>.journal" as they finish; the database itself is
// written from the journal at the end and renamed into place, so an interrupted
// build leaves no file at <out>, and `resume` continues from the last block.
// The result depends only on the grid, mesh, rig, shape and version, never on the
// thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "handpose/builder/pose_grid.h"
#include "handpose/hand/hand_model.h"

namespace handpose {

struct BuildOptions {
  std::string grid_path;
  std::string out_path;
  std::string mesh_path;
  std::string rig_path;
  HandShape shape;
  Handedness hand = Handedness::kRight;
  int threads = 0;      // 0: all cores
  int shard_index = 0;  // build entries of shard shard_index of shard_count
  int shard_count = 1;
  bool resume = false;                        // continue "<out>.journal" from an interrupted build
  int block_size = 1024;                      // entries per journal block
  uint64_t max_poses = kDefaultMaxGridPoses;  // a larger grid is refused (PoseGrid::Parse)
  bool progress = true;                       // a progress bar on stderr
  void Check() const;                         // throws InputError
};

struct BuildResult {
  uint64_t entries = 0;       // in this database (shard)
  uint64_t resumed_from = 0;  // entries taken from the journal
  int64_t damaged_from = -1;  // >= 0: the journal was damaged from this entry on (re-rendered)
  uint64_t failed_views = 0;  // views without a usable hand (status != ok)
  double seconds = 0;         // rendering and features, this run
  bool interrupted = false;   // stopped by *stop; the journal is kept
};

// `stop`, when given, is polled between blocks (set it from a signal handler).
BuildResult BuildDatabase(const BuildOptions& options, const std::atomic<bool>* stop = nullptr);

// The entries [first, last) of a grid of `total` that shard `index` of `count` builds.
void ShardRange(uint64_t total, int index, int count, uint64_t* first, uint64_t* last);

}  // namespace handpose
