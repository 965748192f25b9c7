#include "handpose/database/cell_index.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

namespace handpose {
namespace {

// Squared distance of 64 cells: |a - b| as bytes, widened to 16 bits and
// multiplied-and-added in pairs to 32 (SSE2 or NEON through OpenCV; no
// overflow: 2 x 255^2 per lane and step).
inline uint32_t Distance64(const uint8_t* a, const uint8_t* b) {
#if CV_SIMD128
  cv::v_uint32x4 sum = cv::v_setzero_u32();
  for (int i = 0; i < kNumCells; i += 16) {
    const cv::v_uint8x16 d = cv::v_absdiff(cv::v_load(a + i), cv::v_load(b + i));
    cv::v_uint16x8 lo, hi;
    cv::v_expand(d, lo, hi);
    const cv::v_int16x8 l = cv::v_reinterpret_as_s16(lo), h = cv::v_reinterpret_as_s16(hi);
    sum += cv::v_reinterpret_as_u32(cv::v_dotprod(l, l) + cv::v_dotprod(h, h));
  }
  return cv::v_reduce_sum(sum);
#else
  uint32_t sum = 0;
  for (int i = 0; i < kNumCells; ++i) {
    const int d = static_cast<int>(a[i]) - static_cast<int>(b[i]);
    sum += static_cast<uint32_t>(d * d);
  }
  return sum;
#endif
}

inline uint32_t Distance128(const uint8_t* a, const uint8_t* b) {
  return Distance64(a, b) + Distance64(a + kNumCells, b + kNumCells);
}

using Ranked = std::pair<uint32_t, uint32_t>;  // (squared distance, number): ties to the lower

// The centroid of `centroids` (k x kQueryCells) nearest x.
uint32_t Nearest(const uint8_t* x, const uint8_t* centroids, int k) {
  Ranked best{UINT32_MAX, 0};
  for (int c = 0; c < k; ++c) {
    best = std::min(best, Ranked{Distance128(x, centroids + static_cast<size_t>(c) * kQueryCells),
                                 static_cast<uint32_t>(c)});
  }
  return best.second;
}

// Lloyd's k-means of the rows `points` of x into k centroids, from k of them
// spread over the list; centroids are rounded means (integer sums: the same
// on any machine), an empty cluster keeps its centroid. With fewer points than
// k some centroids repeat and their lists stay empty.
std::vector<uint8_t> KMeans(const std::vector<uint8_t>& x, const std::vector<uint32_t>& points,
                            int k, int iterations) {
  std::vector<uint8_t> centroids(static_cast<size_t>(k) * kQueryCells, 0);
  if (points.empty()) return centroids;
  for (int c = 0; c < k; ++c) {
    const uint32_t p = points[static_cast<size_t>(c) * points.size() / k];
    std::memcpy(&centroids[static_cast<size_t>(c) * kQueryCells], &x[size_t{p} * kQueryCells],
                kQueryCells);
  }
  std::vector<uint64_t> sums(centroids.size());
  std::vector<uint64_t> counts(k);
  for (int it = 0; it < iterations; ++it) {
    std::fill(sums.begin(), sums.end(), 0);
    std::fill(counts.begin(), counts.end(), 0);
    for (const uint32_t p : points) {
      const uint8_t* row = &x[size_t{p} * kQueryCells];
      const uint32_t c = Nearest(row, centroids.data(), k);
      ++counts[c];
      for (int i = 0; i < kQueryCells; ++i) sums[size_t{c} * kQueryCells + i] += row[i];
    }
    for (int c = 0; c < k; ++c) {
      if (counts[c] == 0) continue;
      for (int i = 0; i < kQueryCells; ++i) {
        const size_t at = static_cast<size_t>(c) * kQueryCells + i;
        centroids[at] = static_cast<uint8_t>((sums[at] + counts[c] / 2) / counts[c]);
      }
    }
  }
  return centroids;
}

// Every step-th of `count` rows: the training sample.
std::vector<uint32_t> EveryNth(uint64_t count, uint64_t step) {
  std::vector<uint32_t> rows;
  for (uint64_t r = 0; r < count; r += std::max<uint64_t>(step, 1)) {
    rows.push_back(static_cast<uint32_t>(r));
  }
  return rows;
}

constexpr int kIterations = 8;
constexpr int kCoarseSample = 256;  // training rows per coarse centroid
constexpr int kFineSample = 20;     // training rows per fine centroid
constexpr int kBuildCoarseProbes = 4;
constexpr int kBuildLists = 12;  // lists searched for an entry's graph neighbours

// The fine list of each row of x (two-level: the nearest coarse centroid, then
// the nearest fine one under it, as a query ranks them).
std::vector<uint32_t> AssignLists(const std::vector<uint8_t>& x, uint64_t rows,
                                  const CellIndexArrays& a) {
  std::vector<uint32_t> list(rows);
  for (uint64_t r = 0; r < rows; ++r) {
    const uint8_t* row = &x[r * kQueryCells];
    const uint32_t c = Nearest(row, a.coarse.data(), kCoarseLists);
    list[r] = c * kFinePerCoarse +
              Nearest(row, &a.fine[size_t{c} * kFinePerCoarse * kQueryCells], kFinePerCoarse);
  }
  return list;
}

void TrainCentroids(const std::vector<uint8_t>& x, uint64_t rows, CellIndexArrays* a) {
  const std::vector<uint32_t> coarse_sample = EveryNth(rows, rows / (kCoarseLists * kCoarseSample));
  a->coarse = KMeans(x, coarse_sample, kCoarseLists, kIterations);
  std::vector<std::vector<uint32_t>> groups(kCoarseLists);
  for (const uint32_t r : EveryNth(rows, rows / (kCellLists * kFineSample))) {
    groups[Nearest(&x[size_t{r} * kQueryCells], a->coarse.data(), kCoarseLists)].push_back(r);
  }
  a->fine.resize(static_cast<size_t>(kCellLists) * kQueryCells);
  for (int c = 0; c < kCoarseLists; ++c) {
    std::vector<uint8_t> fine = KMeans(x, groups[c], kFinePerCoarse, kIterations);
    if (groups[c].empty()) {  // no sample here: the coarse centroid itself, repeated
      for (int f = 0; f < kFinePerCoarse; ++f) {
        std::memcpy(&fine[static_cast<size_t>(f) * kQueryCells],
                    &a->coarse[static_cast<size_t>(c) * kQueryCells], kQueryCells);
      }
    }
    std::copy(fine.begin(), fine.end(), &a->fine[static_cast<size_t>(c) * fine.size()]);
  }
}

// The kGraphNearest entries nearest entry `self` (its cells: `query`), through
// the lists, whose cells `list_cells` holds in list order (read in sequence:
// an entry's own cells are two cache misses); widening (more lists) until that
// many are found or every list was seen.
std::vector<uint32_t> GraphNearest(const CellIndex& index, const uint8_t* query, uint32_t self,
                                   const std::vector<uint8_t>& list_cells,
                                   std::vector<uint32_t>* lists) {
  std::vector<Ranked> best;
  for (int probes = kBuildCoarseProbes, count = kBuildLists;; probes *= 4, count *= 8) {
    probes = std::min(probes, kCoarseLists);
    count = std::min(count, probes * kFinePerCoarse);
    NearestLists(index, query, probes, count, lists);
    best.clear();
    for (const uint32_t l : *lists) {
      for (uint32_t pos = index.list_start[l]; pos < index.list_start[l + 1]; ++pos) {
        const uint32_t e = index.list_entries[pos];
        if (e == self) continue;
        const Ranked r{Distance128(query, &list_cells[size_t{pos} * kQueryCells]), e};
        if (best.size() == kGraphNearest && r >= best.back()) continue;
        best.insert(std::lower_bound(best.begin(), best.end(), r), r);
        if (best.size() > kGraphNearest) best.pop_back();
      }
    }
    if (best.size() == kGraphNearest || count == kCellLists) break;
  }
  std::vector<uint32_t> out;
  for (const Ranked& r : best) out.push_back(r.second);
  return out;
}

// The cells of `entries`, both cameras side by side: a 128-byte row each.
std::vector<uint8_t> SideBySide(const uint8_t* cells0, const uint8_t* cells1,
                                const std::vector<uint32_t>& entries) {
  std::vector<uint8_t> x(entries.size() * kQueryCells);
  for (size_t r = 0; r < entries.size(); ++r) {
    std::memcpy(&x[r * kQueryCells], cells0 + size_t{entries[r]} * kNumCells, kNumCells);
    std::memcpy(&x[r * kQueryCells + kNumCells], cells1 + size_t{entries[r]} * kNumCells,
                kNumCells);
  }
  return x;
}

// list_start and list_entries: a stable counting sort of the indexed entries
// (rows of x) by list, the other entries last. Returns x's rows in list order.
std::vector<uint8_t> SortIntoLists(const std::vector<uint8_t>& x,
                                   const std::vector<uint32_t>& indexed, uint64_t n,
                                   CellIndexArrays* a) {
  const uint64_t rows = indexed.size();
  const std::vector<uint32_t> list = AssignLists(x, rows, *a);
  a->list_start.assign(kCellLists + 2, 0);
  for (const uint32_t l : list) ++a->list_start[l + 1];
  for (int l = 0; l < kCellLists; ++l) a->list_start[l + 1] += a->list_start[l];
  a->list_start[kCellLists + 1] = static_cast<uint32_t>(n);
  a->list_entries.resize(n);
  std::vector<uint8_t> sorted(x.size());
  std::vector<uint32_t> fill(a->list_start.begin(), a->list_start.end() - 2);
  for (uint64_t r = 0; r < rows; ++r) {
    const uint32_t at = fill[list[r]]++;
    a->list_entries[at] = indexed[r];
    std::memcpy(&sorted[size_t{at} * kQueryCells], &x[r * kQueryCells], kQueryCells);
  }
  uint32_t rest = a->list_start[kCellLists];
  for (uint64_t e = 0, r = 0; e < n; ++e) {
    if (r < rows && indexed[r] == e) {
      ++r;
    } else {
      a->list_entries[rest++] = static_cast<uint32_t>(e);
    }
  }
  return sorted;
}

// neighbors: each indexed entry's nearest (GraphNearest), then the entries
// that chose it, padded; any other entry lists itself.
void BuildGraph(const std::vector<uint8_t>& list_cells, uint64_t rows, uint64_t n,
                CellIndexArrays* a) {
  std::vector<std::vector<uint32_t>> adjacent(n);
  std::vector<uint32_t> lists;
  const CellIndex view = a->View();
  for (uint64_t pos = 0; pos < rows; ++pos) {
    const uint32_t e = a->list_entries[pos];
    adjacent[e] = GraphNearest(view, &list_cells[pos * kQueryCells], e, list_cells, &lists);
  }
  std::vector<uint8_t> chosen(n);  // how many of a row are its own nearest
  for (uint64_t e = 0; e < n; ++e) chosen[e] = static_cast<uint8_t>(adjacent[e].size());
  for (uint64_t e = 0; e < n; ++e) {
    for (size_t j = 0; j < chosen[e]; ++j) {
      std::vector<uint32_t>& back = adjacent[adjacent[e][j]];
      const uint32_t self = static_cast<uint32_t>(e);
      if (back.size() < kGraphDegree && std::find(back.begin(), back.end(), self) == back.end()) {
        back.push_back(self);
      }
    }
  }
  a->neighbors.resize(n * kGraphDegree);
  for (uint64_t e = 0; e < n; ++e) {
    const std::vector<uint32_t>& row = adjacent[e];
    for (int j = 0; j < kGraphDegree; ++j) {
      a->neighbors[e * kGraphDegree + j] =
          row.empty() ? static_cast<uint32_t>(e) : row[std::min<size_t>(j, row.size() - 1)];
    }
  }
}

}  // namespace

CellIndex CellIndexArrays::View() const {
  return {coarse.data(), fine.data(), list_start.data(), list_entries.data(), neighbors.data()};
}

uint32_t CellDistance(const uint8_t* query, const uint8_t* cells0, const uint8_t* cells1) {
  return Distance64(query, cells0) + Distance64(query + kNumCells, cells1);
}

void NearestLists(const CellIndex& index, const uint8_t* query, int coarse_probes, int count,
                  std::vector<uint32_t>* lists) {
  coarse_probes = std::clamp(coarse_probes, 1, kCoarseLists);
  std::array<Ranked, kCoarseLists> coarse;
  for (int c = 0; c < kCoarseLists; ++c) {
    coarse[c] = {Distance128(query, index.coarse + static_cast<size_t>(c) * kQueryCells),
                 static_cast<uint32_t>(c)};
  }
  std::partial_sort(coarse.begin(), coarse.begin() + coarse_probes, coarse.end());
  thread_local std::vector<Ranked> fine;
  fine.clear();
  for (int j = 0; j < coarse_probes; ++j) {
    const uint32_t first = coarse[j].second * kFinePerCoarse;
    for (uint32_t l = first; l < first + kFinePerCoarse; ++l) {
      fine.push_back({Distance128(query, index.fine + size_t{l} * kQueryCells), l});
    }
  }
  const size_t n = std::min<size_t>(std::max(count, 1), fine.size());
  std::partial_sort(fine.begin(), fine.begin() + n, fine.end());
  lists->clear();
  for (size_t j = 0; j < n; ++j) lists->push_back(fine[j].second);
}

CellIndexArrays BuildCellIndex(const uint8_t* cells0, const uint8_t* cells1, const uint8_t* status0,
                               const uint8_t* status1, uint64_t n) {
  std::vector<uint32_t> indexed;  // the entries with a hand in both views
  for (uint64_t e = 0; e < n; ++e) {
    if (status0[e] == 0 && status1[e] == 0) indexed.push_back(static_cast<uint32_t>(e));
  }
  CellIndexArrays a;
  std::vector<uint8_t> list_cells;
  {
    const std::vector<uint8_t> x = SideBySide(cells0, cells1, indexed);
    TrainCentroids(x, indexed.size(), &a);
    list_cells = SortIntoLists(x, indexed, n, &a);
  }
  BuildGraph(list_cells, indexed.size(), n, &a);
  return a;
}

}  // namespace handpose
