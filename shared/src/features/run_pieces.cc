#include "handpose/features/run_pieces.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "handpose/core/union_find.h"

namespace handpose {
namespace {

constexpr uint64_t kOnes = 0x0101010101010101ull;
constexpr uint64_t kHighs = 0x8080808080808080ull;
constexpr uint64_t kLows = 0x7f7f7f7f7f7f7f7full;

uint64_t Load8(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The high bit of each byte of v that is zero, up to and including the first
// such byte (above it, the classic test may mark more): its lowest set bit
// finds the first zero byte (little-endian).
uint64_t ZeroBytes(uint64_t v) { return (v - kOnes) & ~v & kHighs; }

// The high bit of each byte of v that is not zero, exactly.
uint64_t NonZeroBytes(uint64_t v) { return (((v & kLows) + kLows) | v) & kHighs; }

// The first byte at or after x (before `width`) that is set (kSet) or unset;
// `width` if none. Eight bytes a step, the step's first match by its bit
// position; a search for a set byte first skips 32 unset bytes a step, since
// most of a frame's mask is background.
template <bool kSet>
int FindByte(const uint8_t* p, int x, int width) {
  if constexpr (kSet) {
    for (; x + 32 <= width; x += 32) {
      if ((Load8(p + x) | Load8(p + x + 8) | Load8(p + x + 16) | Load8(p + x + 24)) != 0) break;
    }
  }
  for (; x + 8 <= width; x += 8) {
    const uint64_t v = Load8(p + x);
    const uint64_t hits = kSet ? NonZeroBytes(v) : ZeroBytes(v);
    if (hits != 0) return x + std::countr_zero(hits) / 8;
  }
  while (x < width && (p[x] != 0) != kSet) ++x;
  return x;
}

// The last set byte before x (at or after 0); -1 if none. Eight bytes a step
// from the right, the step's last match by its bit position.
int FindLastSetByte(const uint8_t* p, int x) {
  for (; x >= 8; x -= 8) {
    const uint64_t hits = NonZeroBytes(Load8(p + x - 8));
    if (hits != 0) return x - 8 + (63 - std::countl_zero(hits)) / 8;
  }
  while (x > 0 && p[x - 1] == 0) --x;
  return x - 1;
}

// Appends row y's runs; eight pixels a step through stretches of one value,
// which is most of a mask.
void AppendRowRuns(const uint8_t* p, int width, int y, std::vector<PixelRun>* runs) {
  for (int x = FindByte<true>(p, 0, width); x < width; x = FindByte<true>(p, x, width)) {
    const int from = x;
    x = FindByte<false>(p, x, width);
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

cv::Rect SetPixelsBox(const cv::Mat& binary) {
  CV_Assert(binary.type() == CV_8UC1);
  int top = -1, bottom = -1, left = binary.cols, right = -1;
  for (int y = 0; y < binary.rows; ++y) {
    const uint8_t* p = binary.ptr<uint8_t>(y);
    const int first = FindByte<true>(p, 0, binary.cols);
    if (first == binary.cols) continue;
    if (top < 0) top = y;
    bottom = y;
    left = std::min(left, first);
    right = std::max(right, FindLastSetByte(p, binary.cols));
  }
  if (top < 0) return {};
  return {left, top, right - left + 1, bottom - top + 1};
}

void FindRuns(const cv::Mat& binary, std::vector<PixelRun>* runs) {
  CV_Assert(binary.type() == CV_8UC1);
  runs->clear();
  for (int y = 0; y < binary.rows; ++y) AppendRowRuns(binary.ptr<uint8_t>(y), binary.cols, y, runs);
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
