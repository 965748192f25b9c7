#include "handpose/features/run_pieces.h"

#include <cstdint>
#include <cstring>

#include "handpose/core/union_find.h"

namespace handpose {
namespace {

constexpr uint64_t kOnes = 0x0101010101010101ull;
constexpr uint64_t kHighs = 0x8080808080808080ull;

uint64_t Load8(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Some byte of v is zero (the classic test, exact for "is any byte zero").
bool HasZeroByte(uint64_t v) { return ((v - kOnes) & ~v & kHighs) != 0; }

// Appends row y's runs; eight pixels a step through stretches of one value,
// which is most of a mask.
void AppendRowRuns(const uint8_t* p, int width, int y, std::vector<PixelRun>* runs) {
  int x = 0;
  while (x < width) {
    while (x + 8 <= width && Load8(p + x) == 0) x += 8;
    while (x < width && p[x] == 0) ++x;
    if (x == width) return;
    const int from = x;
    while (x + 8 <= width && !HasZeroByte(Load8(p + x))) x += 8;
    while (x < width && p[x] != 0) ++x;
    runs->push_back({y, from, x, 0});
  }
}

}  // namespace

int RunPieces::Largest() const {
  int best = -1;
  for (int i = 0; i < count(); ++i) {
    if (best < 0 || area[i] > area[best]) best = i;
  }
  return best;
}

void FindRunPieces(const cv::Mat& binary, RunPieces* out) {
  CV_Assert(binary.type() == CV_8UC1);
  std::vector<PixelRun>& runs = out->runs;
  std::vector<int>& parent = out->parent;
  runs.clear();
  size_t previous = 0;  // the first run of the row above
  for (int y = 0; y < binary.rows; ++y) {
    const size_t current = runs.size();
    AppendRowRuns(binary.ptr<uint8_t>(y), binary.cols, y, &runs);
    parent.resize(runs.size());
    for (size_t i = current; i < runs.size(); ++i) parent[i] = static_cast<int>(i);
    // A run above touches this one when they overlap or meet at a corner.
    size_t j = previous;
    for (size_t i = current; i < runs.size(); ++i) {
      while (j < current && runs[j].to < runs[i].from) ++j;
      for (size_t k = j; k < current && runs[k].from <= runs[i].to; ++k) {
        UnionFindJoin(parent, static_cast<int>(i), static_cast<int>(k));
      }
    }
    previous = current;
  }
  // UnionFindJoin keeps the lower run as a root, so a piece's root is its first run
  // and is numbered before any other run of it: raster order.
  out->area.clear();
  for (size_t i = 0; i < runs.size(); ++i) {
    const int root = UnionFindRoot(parent, static_cast<int>(i));
    if (root == static_cast<int>(i)) {
      runs[i].piece = out->count();
      out->area.push_back(0);
    } else {
      runs[i].piece = runs[root].piece;
    }
    out->area[runs[i].piece] += runs[i].to - runs[i].from;
  }
}

}  // namespace handpose
