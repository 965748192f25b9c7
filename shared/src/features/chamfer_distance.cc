#include "handpose/features/chamfer_distance.h"

#include <algorithm>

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

}  // namespace

float ChamferDistance::Compute(const cv::Mat& mask, cv::Mat* distance) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows, stride = w + 2 * kBorder;
  steps_.assign(static_cast<size_t>(stride) * (h + 2 * kBorder), kFar);
  across_.resize(w);
  const auto row = [&](int y) { return steps_.data() + static_cast<size_t>(y + kBorder) * stride; };
  // Forward: from the left and the rows above.
  for (int y = 0; y < h; ++y) {
    uint32_t* t = row(y);
    AcrossRows(w, row(y - 1), row(y - 2), across_.data());
    const uint8_t* m = mask.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int i = x + kBorder;
      t[i] = m[x] ? std::min(across_[x], t[i - 1] + kStraight) : 0;
    }
  }
  // Backward: from the right and the rows below. The moves are symmetric, so
  // a row below is reached as a row above is, mirrored.
  distance->create(h, w, CV_32FC1);
  uint32_t largest = 0;
  for (int y = h - 1; y >= 0; --y) {
    uint32_t* t = row(y);
    AcrossRows(w, row(y + 1), row(y + 2), across_.data());
    float* d = distance->ptr<float>(y);
    for (int x = w - 1; x >= 0; --x) {
      const int i = x + kBorder;
      if (t[i] > kStraight) t[i] = std::min({t[i], across_[x], t[i + 1] + kStraight});
      const uint32_t steps = std::min(t[i], kFar);
      largest = std::max(largest, steps);
      d[x] = static_cast<float>(steps) * kPerStep;
    }
  }
  // The conversion is monotonic: the largest of the distances.
  return static_cast<float>(largest) * kPerStep;
}

}  // namespace handpose
