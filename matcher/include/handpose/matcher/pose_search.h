// The search behind one interface (as FAISS's Index): given the features of
// both camera views, the k database entries that match best.
//
// The default (GraphSearch): the k nearest entries on both cameras' 128 cells,
// through the cell index the builder stores in the database (cell_index.h), in
// a few hundred distance evaluations; ExhaustiveSearch is its reference.
//
// The paper's rule of section 3.3 (TwoStageSearch, `--search paper`): the camera whose hand region
// is bigger gives the proportions; stage 1 keeps the entries whose three proportions (of that
// camera) are each within their threshold of the query's; stage 2 ranks those by Euclidean distance
// on the cells of the other camera (the paper) or of both cameras. When stage 1 keeps fewer than
// `min_candidates` (the paper: none) the thresholds grow by `widen_factor` and stage 1 runs again,
// up to `max_widenings` times; if it still finds nothing, every entry is ranked (an exhaustive
// stage 2). Ties go to the lower entry. Growing from small thresholds to a candidate count adapts
// the screening to the database's density: a few thousand candidates where poses are dense, a wide
// box where they are sparse.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "handpose/database/database_format.h"
#include "handpose/database/pose_database.h"

namespace handpose {

enum class Stage2Cells { kOtherCamera, kBothCameras };
enum class SearchMethod {
  kGraph,  // the cell index (default)
  kPaper,  // the two-stage rule
  kExact,  // every entry
};

struct SearchOptions {
  SearchMethod method = SearchMethod::kGraph;
  // GraphSearch: the nearest entries kept while walking the graph (raised to
  // k when smaller). More finds the exact nearest more often and costs more:
  // bench_search prints the trade-off.
  int ef = 48;
  // Th_tall, Th_topheavy, Th_rightbiased. Wider is more accurate and slower: on
  // the natural database 0.015 keeps ~1,500 candidates (10k queries/s), 0.03
  // ~10,000 (2-3k queries/s) for about 1 degree less finger error; the whole
  // pipeline stays above 500 frame pairs/s either way, so accuracy wins.
  std::array<float, kNumProportions> thresholds{0.03f, 0.03f, 0.03f};
  Stage2Cells cells = Stage2Cells::kBothCameras;
  // Neighbours returned (the estimator asks more for its local regression
  // and blends these when that is off): for the blend, on the tuning seed's
  // synergy set 4 beat 1, 2, 3, 5, 7, 10 and 25, and 10 on the in-prior
  // natural set too.
  int k = 4;
  int min_candidates = 1;     // widen until stage 1 keeps at least this many (1: the paper)
  float widen_factor = 2.0f;  // threshold growth per widening
  int max_widenings = 6;      // widenings before the exhaustive stage 2
  void Check() const;         // throws InputError
};

struct Neighbor {
  uint32_t entry;
  float distance;  // Euclidean, in cell units (0..255 per cell)
};

struct SearchResult {
  bool hand = false;                // false: neither view has a hand; nothing was searched
  int stage1_camera = -1;           // the camera whose proportions screened
  uint64_t candidates = 0;          // entries that passed stage 1
  int widenings = 0;                // threshold doublings needed
  bool exhaustive = false;          // stage 1 found nothing even widened
  std::vector<Neighbor> neighbors;  // best first
};

using QueryViews = std::array<StoredView, 2>;

class PoseSearch {
 public:
  virtual ~PoseSearch() = default;
  virtual void Search(const QueryViews& query, SearchResult* result) const = 0;
};

// Stage 1 through the database's proportion index (a few buckets, not every entry).
// Not thread-safe: one instance a thread (it keeps a scratch buffer).
class TwoStageSearch : public PoseSearch {
 public:
  TwoStageSearch(const PoseDatabase& db, const SearchOptions& options);
  void Search(const QueryViews& query, SearchResult* result) const override;

 private:
  const PoseDatabase& db_;
  SearchOptions options_;
  mutable std::vector<uint32_t> scratch_;  // stage-1 candidates
};

// The nearest entries on both cameras' cells through the database's cell index:
// the entries of the query's nearest list start a best-first walk over the
// graph that keeps the `ef` nearest seen and ends when the nearest entry not
// yet expanded is farther than all of them. A query with one view goes to the
// two-stage rule on that view (the graph links entries with both).
// Not thread-safe: one instance a thread (scratch buffers).
class GraphSearch : public PoseSearch {
 public:
  GraphSearch(const PoseDatabase& db, const SearchOptions& options);
  void Search(const QueryViews& query, SearchResult* result) const override;

 private:
  using Ranked = std::pair<uint32_t, uint32_t>;  // (squared distance, entry)
  // The distances of those of `entries` not measured yet this query, into
  // nearest_ and frontier_.
  void Measure(const uint8_t* query, const uint32_t* entries, int count,
               SearchResult* result) const;

  const PoseDatabase& db_;
  SearchOptions options_;
  TwoStageSearch one_view_;
  mutable std::vector<uint32_t> seen_;  // per entry: the last query that measured it
  mutable uint32_t query_number_ = 0;
  mutable std::vector<Ranked> nearest_;   // the ef nearest seen, nearest first
  mutable std::vector<Ranked> frontier_;  // a min-heap of entries to expand
  mutable std::vector<uint32_t> lists_, fresh_;
};

// The search `options.method` names, over `db`.
std::unique_ptr<PoseSearch> MakeSearch(const PoseDatabase& db, const SearchOptions& options);

// The same rule by scanning every entry: the reference the index must agree with.
class LinearTwoStageSearch : public PoseSearch {
 public:
  LinearTwoStageSearch(const PoseDatabase& db, const SearchOptions& options);
  void Search(const QueryViews& query, SearchResult* result) const override;

 private:
  const PoseDatabase& db_;
  SearchOptions options_;
};

// No stage 1: the nearest entries on the stage-2 cells over the whole database.
class ExhaustiveSearch : public PoseSearch {
 public:
  ExhaustiveSearch(const PoseDatabase& db, const SearchOptions& options);
  void Search(const QueryViews& query, SearchResult* result) const override;

 private:
  const PoseDatabase& db_;
  SearchOptions options_;
};

}  // namespace handpose
