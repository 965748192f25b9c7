#include "handpose/rgbd/euclidean_clusters.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "handpose/core/union_find.h"

namespace handpose {
namespace {

constexpr uint64_t kEmpty = ~uint64_t{0};

// A cell's three coordinates in 21 bits each (+/- 2^20 cells: kilometres at
// any tolerance a sensor needs).
uint64_t CellKey(int x, int y, int z) {
  const auto field = [](int c) { return static_cast<uint64_t>(c + (1 << 20)) & 0x1fffff; };
  return field(x) << 42 | field(y) << 21 | field(z);
}

// Open addressing from a cell to its index among the cells seen: a table
// twice the points' size keeps the probes short.
class CellTable {
 public:
  explicit CellTable(size_t points) {
    size_t capacity = 16;
    shift_ = 60;
    while (capacity < 2 * points) capacity *= 2, --shift_;
    keys_.assign(capacity, kEmpty);
    index_.assign(capacity, -1);
  }
  // The cell's index; a new cell gets the next one.
  int Add(uint64_t key) {
    size_t slot = Slot(key);
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & (keys_.size() - 1);
    if (keys_[slot] == kEmpty) {
      keys_[slot] = key;
      index_[slot] = count_++;
    }
    return index_[slot];
  }
  int Find(uint64_t key) const {  // -1: no such cell
    for (size_t slot = Slot(key); keys_[slot] != kEmpty; slot = (slot + 1) & (keys_.size() - 1)) {
      if (keys_[slot] == key) return index_[slot];
    }
    return -1;
  }

 private:
  // Fibonacci hashing: the product's top bits, which every bit of the key
  // reaches (its middle bits never see x, the key's top field: the cells of a
  // row along x all fell on one slot).
  size_t Slot(uint64_t key) const {
    return static_cast<size_t>((key * 0x9e3779b97f4a7c15ull) >> shift_);
  }
  int shift_;  // 64 - log2(capacity)
  std::vector<uint64_t> keys_;
  std::vector<int> index_;
  int count_ = 0;
};

// A cell one tolerance wide, as its eight octants: an octant's points are
// within 0.87 tolerances of each other, so each octant is one piece of a
// cluster, and two octants are joined by the first pair of their points found
// within the tolerance.
struct Cell {
  Eigen::Vector3i at;                                        // cell coordinates
  std::array<int, 8> heads{-1, -1, -1, -1, -1, -1, -1, -1};  // each octant's first point
  uint8_t occupied = 0;                                      // bit k: octant k has points
};

// The neighbours a cell's points are compared with: the 13 cells on one side.
constexpr int kNeighbours = 13;
std::array<Eigen::Vector3i, kNeighbours> OneSidedNeighbours() {
  std::array<Eigen::Vector3i, kNeighbours> out;
  int n = 0;
  for (int dx = 0; dx <= 1; ++dx) {
    for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy) {
      for (int dz = dx == 0 && dy == 0 ? 1 : -1; dz <= 1; ++dz) out[n++] = {dx, dy, dz};
    }
  }
  return out;
}

// Per neighbour and octant a of a cell, the octants b of the neighbour whose
// points can be within the tolerance of a's: the gap between them, in
// half-cells per axis, under two (one tolerance). A gap of exactly two is kept
// too: rounding can put a point on either side of a border.
using OctantMasks = std::array<std::array<uint8_t, 8>, kNeighbours>;
OctantMasks MeetingOctants(const std::array<Eigen::Vector3i, kNeighbours>& neighbours) {
  OctantMasks out{};
  for (int n = 0; n < kNeighbours; ++n) {
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b) {
        int gap2 = 0;
        for (int k = 0; k < 3; ++k) {
          const int d = 2 * neighbours[n][k] + ((b >> k) & 1) - ((a >> k) & 1);
          const int gap = std::max(std::abs(d) - 1, 0);
          gap2 += gap * gap;
        }
        if (gap2 <= 4) out[n][a] |= static_cast<uint8_t>(1 << b);
      }
    }
  }
  return out;
}

// f(k) for each bit k set in `bits`, lowest first.
template <typename F>
void ForEachBit(unsigned bits, F f) {
  for (; bits != 0; bits &= bits - 1) f(std::countr_zero(bits));
}

}  // namespace

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const EuclideanClusterOptions& options) {
  const int n = static_cast<int>(points.size());
  const float half = static_cast<float>(options.tolerance_m / 2);
  const float tolerance2 = static_cast<float>(options.tolerance_m * options.tolerance_m);
  std::vector<int> next(n, -1), parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> finite(n);
  CellTable table(points.size());
  std::vector<Cell> cells;
  for (int i = 0; i < n; ++i) {
    finite[i] = points[i].allFinite();
    if (!finite[i]) continue;  // in no cluster
    // Half-cells; a cell is two of them (>> rounds down for negatives too).
    const Eigen::Vector3i h = (points[i] / half).array().floor().cast<int>();
    const Eigen::Vector3i c(h.x() >> 1, h.y() >> 1, h.z() >> 1);
    const int cell = table.Add(CellKey(c.x(), c.y(), c.z()));
    if (cell == static_cast<int>(cells.size())) cells.push_back({c});
    const int octant = (h.x() & 1) | (h.y() & 1) << 1 | (h.z() & 1) << 2;
    cells[cell].occupied |= static_cast<uint8_t>(1 << octant);
    int& head = cells[cell].heads[octant];
    if (head >= 0) UnionFindJoin(parent, i, head);  // an octant is one piece
    next[i] = head;
    head = i;
  }
  // Two octants' pieces, unless already one: the first pair within the tolerance joins them.
  const auto join_octants = [&](int a, int b) {
    if (UnionFindRoot(parent, a) == UnionFindRoot(parent, b)) return;
    for (int i = a; i >= 0; i = next[i]) {
      for (int j = b; j >= 0; j = next[j]) {
        if ((points[i] - points[j]).squaredNorm() <= tolerance2) {
          UnionFindJoin(parent, i, j);
          return;
        }
      }
    }
  };
  // Cell by cell: its octants against each other and against those of the
  // cells on one side of it (13 of the 26 neighbours), so each pair once.
  static const std::array<Eigen::Vector3i, kNeighbours> neighbours = OneSidedNeighbours();
  static const OctantMasks meeting = MeetingOctants(neighbours);
  for (const Cell& cell : cells) {
    ForEachBit(cell.occupied, [&](int a) {
      ForEachBit(cell.occupied & ~((2u << a) - 1),
                 [&](int b) { join_octants(cell.heads[a], cell.heads[b]); });
    });
    for (int k = 0; k < kNeighbours; ++k) {
      const Eigen::Vector3i o = cell.at + neighbours[k];
      const int other = table.Find(CellKey(o.x(), o.y(), o.z()));
      if (other < 0) continue;
      const Cell& near = cells[other];
      ForEachBit(cell.occupied, [&](int a) {
        ForEachBit(near.occupied & meeting[k][a],
                   [&](int b) { join_octants(cell.heads[a], near.heads[b]); });
      });
    }
  }
  // Gather by root (each root is its cluster's lowest index, so the clusters
  // come in the order of their lowest index), keep those of allowed size.
  std::vector<int> cluster_of(n, -1);
  std::vector<std::vector<int>> clusters;
  for (int i = 0; i < n; ++i) {
    if (!finite[i]) continue;
    const int root = UnionFindRoot(parent, i);
    if (cluster_of[root] < 0) {
      cluster_of[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[cluster_of[root]].push_back(i);
  }
  std::erase_if(clusters, [&](const std::vector<int>& c) {
    const int size = static_cast<int>(c.size());
    return size < options.min_points || size > options.max_points;
  });
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace handpose
