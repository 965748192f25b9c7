#include "handpose/features/chamfer_distance.h"

#include <algorithm>
#include <cstdint>

#include "handpose/core/error.h"
#include "handpose/core/vector_clones.h"

namespace handpose {
namespace {

constexpr int kBorder = 2;             // the mask's reach: two pixels
constexpr uint32_t kStraight = 65536;  // round(1 * 2^16)
constexpr uint32_t kDiagonal = 91750;  // round(1.4 * 2^16)
constexpr uint32_t kKnight = 143976;   // round(2.1969 * 2^16)
constexpr float kPerStep = 1.0f / 65536;
// Outside the image: farther than anything inside can be (8,192 pixels), and
// what a pixel with nothing unset in reach gets.
constexpr uint32_t kFar = (1u << 29) - 1;

// across[x] = the best of reaching row r's pixel x from rows r - dir and
// r - 2 dir (near: row r - dir, far: row r - 2 dir), each row padded by kBorder.
HANDPOSE_VECTOR_CLONES
void AcrossRows(int width, const uint32_t* __restrict near, const uint32_t* __restrict far,
                uint32_t* __restrict across) {
  for (int x = 0; x < width; ++x) {
    const int i = x + kBorder;
    uint32_t best = std::min(near[i - 2] + kKnight, near[i - 1] + kDiagonal);
    best = std::min(best, near[i] + kStraight);
    best = std::min(best, near[i + 1] + kDiagonal);
    best = std::min(best, near[i + 2] + kKnight);
    best = std::min(best, far[i - 1] + kKnight);
    best = std::min(best, far[i + 1] + kKnight);
    across[x] = best;
  }
}

// The move along the row, t[x] = min(t[x], t[x -+ 1] + kStraight) in order
// from the left (forward) or from the right, over `blocks` blocks of kLanes
// values: a chain through the row that a plain loop takes a pixel at a time,
// an add and a minimum each. As t[x] = min over j of (t[j] + |x - j|
// kStraight), it is a running minimum of t[j] less its offset in the block,
// which the lanes take a block at a time: three shifts within the block, and
// the block before's last value a step on. Values and offsets stay below
// 2^31: signed lanes. Past the row's end is far (kFar).
typedef int32_t Lanes __attribute__((vector_size(32)));
constexpr int kLanes = 8;

template <bool kForward>
[[gnu::always_inline]] inline void AlongRow(int blocks, int32_t* t) {
  // Shifting lanes one way or the other, the vacated lanes taking `none`
  // (lane 8 of the shuffle's pair).
  const Lanes none = Lanes{} + INT32_MAX;
  const Lanes position = kForward ? Lanes{0, 1, 2, 3, 4, 5, 6, 7} : Lanes{7, 6, 5, 4, 3, 2, 1, 0};
  const Lanes offsets = position * static_cast<int32_t>(kStraight);
  // Each lane takes the lane 1, 2 or 4 before it in the scan's order (lane 8:
  // `none`).
  constexpr Lanes kBy1 = kForward ? Lanes{8, 0, 1, 2, 3, 4, 5, 6} : Lanes{1, 2, 3, 4, 5, 6, 7, 8};
  constexpr Lanes kBy2 = kForward ? Lanes{8, 8, 0, 1, 2, 3, 4, 5} : Lanes{2, 3, 4, 5, 6, 7, 8, 8};
  constexpr Lanes kBy4 = kForward ? Lanes{8, 8, 8, 8, 0, 1, 2, 3} : Lanes{4, 5, 6, 7, 8, 8, 8, 8};
  constexpr Lanes kLast = Lanes{} + (kForward ? kLanes - 1 : 0);
  Lanes carry = Lanes{} + static_cast<int32_t>(kFar + kStraight);
  for (int b = 0; b < blocks; ++b) {
    int32_t* block = t + kLanes * (kForward ? b : blocks - 1 - b);
    Lanes v;
    __builtin_memcpy(&v, block, sizeof v);
    v -= offsets;
    Lanes w = __builtin_shuffle(v, none, kBy1);
    v = v < w ? v : w;
    w = __builtin_shuffle(v, none, kBy2);
    v = v < w ? v : w;
    w = __builtin_shuffle(v, none, kBy4);
    v = v < w ? v : w;
    // The carry from the block's own last lane: the chain from block to
    // block is a minimum and an add.
    w = __builtin_shuffle(v, kLast);
    v = v < carry ? v : carry;
    carry = (w < carry ? w : carry) + static_cast<int32_t>(kLanes * kStraight);
    v += offsets;
    __builtin_memcpy(block, &v, sizeof v);
  }
}

// Row y's forward pass from its mask row and the moves from the rows above.
HANDPOSE_VECTOR_CLONES
void ForwardRow(int width, const uint8_t* __restrict mask, const uint32_t* __restrict across,
                int32_t* __restrict along, uint32_t* __restrict t) {
  const int padded = (width + kLanes - 1) / kLanes * kLanes;
  for (int x = 0; x < width; ++x) along[x] = mask[x] ? static_cast<int32_t>(across[x]) : 0;
  for (int x = width; x < padded; ++x) along[x] = kFar;
  AlongRow<true>(padded / kLanes, along);
  for (int x = 0; x < width; ++x) t[x] = static_cast<uint32_t>(along[x]);
}

// Row y's backward pass (from the moves from the rows below) into its
// distances; returns the row's largest, in steps.
HANDPOSE_VECTOR_CLONES
uint32_t BackwardRow(int width, const uint32_t* __restrict across, int32_t* __restrict along,
                     uint32_t* __restrict t, float* __restrict distance) {
  const int padded = (width + kLanes - 1) / kLanes * kLanes, pad = padded - width;
  for (int x = 0; x < pad; ++x) along[x] = kFar;
  int32_t* row = along + pad;
  for (int x = 0; x < width; ++x) row[x] = static_cast<int32_t>(std::min(t[x], across[x]));
  AlongRow<false>(padded / kLanes, along);
  uint32_t largest = 0;
  for (int x = 0; x < width; ++x) {
    const uint32_t steps = std::min(static_cast<uint32_t>(row[x]), kFar);
    t[x] = steps;
    largest = std::max(largest, steps);
    distance[x] = static_cast<float>(steps) * kPerStep;
  }
  return largest;
}

}  // namespace

float ChamferDistance::Compute(const cv::Mat& mask, cv::Mat* distance) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows, stride = w + 2 * kBorder;
  steps_.assign(static_cast<size_t>(stride) * (h + 2 * kBorder), kFar);
  across_.resize(w);
  along_.resize(static_cast<size_t>(w + kLanes));
  const auto row = [&](int y) { return steps_.data() + static_cast<size_t>(y + kBorder) * stride; };
  // Forward: from the rows above and the left.
  for (int y = 0; y < h; ++y) {
    AcrossRows(w, row(y - 1), row(y - 2), across_.data());
    ForwardRow(w, mask.ptr<uint8_t>(y), across_.data(), along_.data(), row(y) + kBorder);
  }
  // Backward: from the rows below and the right. The moves are symmetric, so
  // a row below is reached as a row above is, mirrored.
  distance->create(h, w, CV_32FC1);
  uint32_t largest = 0;
  for (int y = h - 1; y >= 0; --y) {
    AcrossRows(w, row(y + 1), row(y + 2), across_.data());
    largest = std::max(largest, BackwardRow(w, across_.data(), along_.data(), row(y) + kBorder,
                                            distance->ptr<float>(y)));
  }
  // The conversion is monotonic: the largest of the distances.
  return static_cast<float>(largest) * kPerStep;
}

}  // namespace handpose
