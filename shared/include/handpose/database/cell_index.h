// The cell index (docs/database-format.md): the k entries nearest a query on
// both cameras' 128 cells in a few hundred distance evaluations instead of one
// per entry. Two parts, both built by the writer and stored in the file:
//  - lists: a two-level k-means (kCoarseLists centroids, kFinePerCoarse under
//    each) puts every entry whose two views have a hand in the list of its
//    nearest fine centroid; a query starts from the entries of its nearest list;
//  - a graph: each such entry's kGraphNearest nearest entries (found through
//    the lists) and the entries that have it among theirs, kGraphDegree slots
//    padded by repeating the last. A best-first walk over it from the start
//    finds the nearest entries (pose_search.h's GraphSearch).
// Integer arithmetic throughout, so the same cells give the same bytes on any
// machine.
#pragma once

#include <cstdint>
#include <vector>

#include "handpose/features/hand_features.h"

namespace handpose {

inline constexpr int kQueryCells = 2 * kNumCells;  // camera 0's cells, then camera 1's
inline constexpr int kCoarseLists = 128;
inline constexpr int kFinePerCoarse = 64;
inline constexpr int kCellLists = kCoarseLists * kFinePerCoarse;  // fine list c * 64 + f under c
inline constexpr int kGraphNearest = 16;
inline constexpr int kGraphDegree = 32;

// The stored arrays (pointers into the mapped file).
struct CellIndex {
  const uint8_t* coarse = nullptr;         // kCoarseLists x kQueryCells centroids
  const uint8_t* fine = nullptr;           // kCellLists x kQueryCells centroids
  const uint32_t* list_start = nullptr;    // kCellLists + 2 positions in list_entries
  const uint32_t* list_entries = nullptr;  // N entry numbers, list after list; the rest last
  const uint32_t* neighbors = nullptr;     // N x kGraphDegree entry numbers
};

// The index's arrays in memory, as the writer stores them.
struct CellIndexArrays {
  std::vector<uint8_t> coarse, fine;
  std::vector<uint32_t> list_start, list_entries, neighbors;
  CellIndex View() const;
};

// Squared Euclidean distance of 128 query cells and an entry's two views.
uint32_t CellDistance(const uint8_t* query, const uint8_t* cells0, const uint8_t* cells1);

// The `count` fine lists nearest the query among those under its
// `coarse_probes` nearest coarse centroids, nearest first, into *lists.
void NearestLists(const CellIndex& index, const uint8_t* query, int coarse_probes, int count,
                  std::vector<uint32_t>* lists);

// The index of n entries from each camera's cells (n x kNumCells) and status
// (0: a hand). Entries without a hand in both views are in no list and no
// graph row of theirs is read (their row holds their own number).
CellIndexArrays BuildCellIndex(const uint8_t* cells0, const uint8_t* cells1, const uint8_t* status0,
                               const uint8_t* status1, uint64_t n);

}  // namespace handpose
