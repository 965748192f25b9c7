#include "handpose/matcher/skin_colour.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace handpose {

bool IsSkinColour(const cv::Vec3b& bgr) {
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  // Red is the largest channel of skin under any light near white.
  if (r < 30 || r < g || r < b) return false;
  const int low = std::min(g, b);
  const int chroma = r - low;
  const double saturation = static_cast<double>(chroma) / r;
  if (saturation < 0.12 || saturation > 0.85) return false;
  // Hue in degrees from red, -60..60 here: skin lies between a little purple
  // (-50, the paper's 310) and orange-yellow (40; the paper's 33 plus room for
  // warm light).
  const double hue = 60.0 * (g - b) / std::max(chroma, 1);
  return hue >= -50 && hue <= 40;
}

double SkinFraction(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& content) {
  // Every other pixel of every other row; eight mask bytes a step where none
  // of their four sampled ones is set (most of a frame is background).
  constexpr uint64_t kSampledBytes = 0x00ff00ff00ff00ffull;  // even columns, little-endian
  int pixels = 0, skin = 0;
  const auto sample = [&](const uint8_t* m, const cv::Vec3b* p, int x) {
    if (m[x] == 0) return;
    ++pixels;
    skin += IsSkinColour(p[x]);
  };
  // The box's first even row and column: the samples of the whole frame.
  const cv::Rect whole({}, mask.size());
  const cv::Rect area = content.empty() ? whole : content & whole;
  for (int y = (area.y + 1) & ~1; y < area.br().y; y += 2) {
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    int x = (area.x + 1) & ~1;
    for (; x + 8 <= area.br().x; x += 8) {
      uint64_t bytes;
      std::memcpy(&bytes, m + x, sizeof bytes);
      if ((bytes & kSampledBytes) == 0) continue;
      for (int i = x; i < x + 8; i += 2) sample(m, p, i);
    }
    for (; x < area.br().x; x += 2) sample(m, p, x);
  }
  return pixels > 0 ? static_cast<double>(skin) / pixels : 0.0;
}

}  // namespace handpose
