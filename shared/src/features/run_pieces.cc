#include "handpose/features/run_pieces.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "byte_scan.h"
#include "handpose/core/union_find.h"

namespace handpose {
namespace {

// Appends row y's runs; `end` is the end of the image's memory (the bytes
// past a row up to it may be read). The row as bits, 64 pixels a step; a run
// starts or ends where a pixel differs from the one before it, and those are
// found a bit at a time: the cost goes with the runs, not with their lengths.
void AppendRowRuns(const uint8_t* p, int width, const uint8_t* end, int y,
                   std::vector<PixelRun>* runs) {
  int from = -1;  // the open run's first column (-1: none)
  for (int x = 0; x < width; x += 64) {
    const int n = std::min(64, width - x);
    uint64_t set;
    if (end - (p + x) >= 64) {
      // The row's last pixels with what follows them, which does not count:
      // unset past the row's end, a run open there ends at it.
      set = SetBits64(p + x) & (n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1);
    } else {  // the image's last bytes
      uint8_t tail[64] = {};
      std::memcpy(tail, p + x, static_cast<size_t>(n));
      set = SetBits64(tail);
    }
    for (uint64_t edges = set ^ ((set << 1) | (from >= 0)); edges != 0; edges &= edges - 1) {
      const int at = x + std::countr_zero(edges);
      if (from < 0) {
        from = at;
      } else {
        runs->push_back({y, from, at, 0});
        from = -1;
      }
    }
  }
  if (from >= 0) runs->push_back({y, from, width, 0});  // set up to the row's end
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
    const int first = FindSetByte(p, 0, binary.cols);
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
  for (int y = 0; y < binary.rows; ++y) {
    AppendRowRuns(binary.ptr<uint8_t>(y), binary.cols, binary.dataend, y, runs);
  }
}

void FindRunPieces(const cv::Mat& binary, RunPieces* out) {
  CV_Assert(binary.type() == CV_8UC1);
  std::vector<PixelRun>& runs = out->runs;
  std::vector<int>& parent = out->parent;
  runs.clear();
  size_t previous = 0;  // the first run of the row above
  for (int y = 0; y < binary.rows; ++y) {
    const size_t current = runs.size();
    AppendRowRuns(binary.ptr<uint8_t>(y), binary.cols, binary.dataend, y, &runs);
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
