#include "handpose/rgbd/euclidean_clusters.h"

#include <algorithm>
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
Eigen::Vector3i CellOf(uint64_t key) {
  const auto field = [&](int shift) {
    return static_cast<int>((key >> shift) & 0x1fffff) - (1 << 20);
  };
  return {field(42), field(21), field(0)};
}

// Open addressing from cell to the first of its points (the rest chained
// through `next`): a table twice the points' size keeps the probes short.
class CellTable {
 public:
  explicit CellTable(size_t points) {
    size_t capacity = 16;
    while (capacity < 2 * points) capacity *= 2;
    keys_.assign(capacity, kEmpty);
    heads_.assign(capacity, -1);
  }
  // The head of the cell's chain, to be set to a new point; -1 when empty.
  int& Head(uint64_t key) {
    size_t slot = Slot(key);
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & (keys_.size() - 1);
    keys_[slot] = key;
    return heads_[slot];
  }
  // f(key, head) for every cell, in the table's (deterministic) order.
  template <typename F>
  void ForEachCell(F f) const {
    for (size_t slot = 0; slot < keys_.size(); ++slot) {
      if (keys_[slot] != kEmpty) f(keys_[slot], heads_[slot]);
    }
  }
  int Find(uint64_t key) const {
    for (size_t slot = Slot(key); keys_[slot] != kEmpty; slot = (slot + 1) & (keys_.size() - 1)) {
      if (keys_[slot] == key) return heads_[slot];
    }
    return -1;
  }

 private:
  size_t Slot(uint64_t key) const {
    return static_cast<size_t>((key * 0x9e3779b97f4a7c15ull) >> 20) & (keys_.size() - 1);
  }
  std::vector<uint64_t> keys_;
  std::vector<int> heads_;
};

}  // namespace

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const EuclideanClusterOptions& options) {
  const int n = static_cast<int>(points.size());
  const float cell = static_cast<float>(options.tolerance_m);
  const float tolerance2 = cell * cell;
  std::vector<int> next(n, -1), parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> finite(n);
  CellTable table(points.size());
  for (int i = 0; i < n; ++i) {
    finite[i] = points[i].allFinite();
    if (!finite[i]) continue;  // in no cluster
    const Eigen::Vector3i c = (points[i] / cell).array().floor().cast<int>();
    int& head = table.Head(CellKey(c.x(), c.y(), c.z()));
    next[i] = head;
    head = i;
  }
  // Cell by cell: its points against each other and against every point of
  // the cells on one side of it (13 of the 26 neighbours), so each pair once
  // and a neighbour's lookup serves all of the cell's points.
  const auto join_near = [&](int from, int to_first, bool same_cell) {
    for (int i = from; i >= 0; i = next[i]) {
      for (int j = same_cell ? next[i] : to_first; j >= 0; j = next[j]) {
        if ((points[i] - points[j]).squaredNorm() <= tolerance2) UnionFindJoin(parent, i, j);
      }
    }
  };
  table.ForEachCell([&](uint64_t key, int head) {
    join_near(head, head, true);
    const Eigen::Vector3i c = CellOf(key);
    for (int dx = 0; dx <= 1; ++dx) {
      for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy) {
        for (int dz = dx == 0 && dy == 0 ? 1 : -1; dz <= 1; ++dz) {
          const int other = table.Find(CellKey(c.x() + dx, c.y() + dy, c.z() + dz));
          if (other >= 0) join_near(head, other, false);
        }
      }
    }
  });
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
