#include "handpose/rgbd/skin_classifier.h"

#include <algorithm>
#include <cstdlib>

namespace handpose {
namespace {

// The p-quantile of values (copied: sorted here).
float Quantile(std::vector<float> values, double p) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(p * (values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace

Hsv ToHsv(uint8_t r8, uint8_t g8, uint8_t b8) {
  const float r = r8 / 255.0f, g = g8 / 255.0f, b = b8 / 255.0f;
  const float mx = std::max({r, g, b}), mn = std::min({r, g, b});
  Hsv c;
  c.v = mx;
  c.s = mx > 0 ? (mx - mn) / mx : 0;
  if (mx == mn) return c;
  if (mx == r) {
    c.h = 60 * (g - b) / (mx - mn);
    if (c.h < 0) c.h += 360;
  } else if (mx == g) {
    c.h = 60 * (b - r) / (mx - mn) + 120;
  } else {
    c.h = 60 * (r - g) / (mx - mn) + 240;
  }
  return c;
}

bool SunlightRule(uint8_t r, uint8_t g, uint8_t b) {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  return r > 95 && g > 40 && b > 20 && mx - mn > 15 && std::abs(r - g) > 15 && r > g && r > b;
}

bool ArtificialRule(uint8_t r, uint8_t g, uint8_t b) {
  return r > 220 && g > 210 && b > 170 && std::abs(r - g) <= 15 && r > b && g > b;
}

bool HueRule(const Hsv& c) { return (c.h < 33 || c.h > 310) && c.s > 0.19f && c.s < 0.81f; }

bool SkinClassifier::IsSkin(uint8_t r, uint8_t g, uint8_t b) const {
  const auto rgb_rule = [&] { return SunlightRule(r, g, b) || ArtificialRule(r, g, b); };
  if (!learned_) {
    if (mode_ == SkinMode::kPaper) return rgb_rule() && HueRule(ToHsv(r, g, b));
    if (rgb_rule()) return true;  // adaptive: any rule proposes, the shape confirms
    const Hsv c = ToHsv(r, g, b);
    return HueRule(c) && c.v > 0.12f;
  }
  if (mode_ == SkinMode::kPaper && !rgb_rule()) return false;
  const Hsv c = ToHsv(r, g, b);
  const bool hue =
      (c.h >= t_.low_min && c.h <= t_.low_max) || (c.h >= t_.high_min && c.h <= t_.high_max);
  const bool saturation = c.s > t_.s_min && c.s < t_.s_max;
  if (mode_ == SkinMode::kPaper) return hue && saturation;
  return hue && saturation && c.v >= t_.v_min && c.v <= t_.v_max;
}

void SkinClassifier::Learn(const std::vector<Hsv>& hand) {
  pending_.insert(pending_.end(), hand.begin(), hand.end());
  if (++calls_ % kEvery != 0) return;
  std::vector<float> low, high, s, v;
  for (const Hsv& c : pending_) {
    (c.h < 180 ? low : high).push_back(c.h);
    s.push_back(c.s);
    v.push_back(c.v);
  }
  pending_.clear();
  if (s.size() < 50) return;
  // Robust ends of each channel (the 2nd and 98th percentiles) with a margin:
  // the hand's edges mix in the background, the extremes are not skin.
  Thresholds t;
  if (low.size() > s.size() / 20) {
    t.low_min = std::max(0.0f, Quantile(low, 0.02) - 4);
    t.low_max = std::min(60.0f, Quantile(low, 0.98) + 4);
  }
  if (high.size() > s.size() / 20) {
    t.high_min = std::max(280.0f, Quantile(high, 0.02) - 4);
    t.high_max = 360;
  }
  t.s_min = std::max(0.05f, Quantile(s, 0.02) - 0.05f);
  t.s_max = std::min(0.95f, Quantile(s, 0.98) + 0.05f);
  // A finger curled away from the light is darker than the hand it was
  // learned from (its tip lost, dark skin the most): a wide margin below.
  t.v_min = std::max(0.04f, Quantile(v, 0.02) * 0.7f);
  t.v_max = std::min(1.0f, Quantile(v, 0.98) * 1.2f);
  recent_.push_back(t);
  if (recent_.size() > 5) recent_.erase(recent_.begin());
  // The mean of the recent estimates (the paper averages them).
  Thresholds mean;
  for (float Thresholds::*field :
       {&Thresholds::low_min, &Thresholds::low_max, &Thresholds::high_min, &Thresholds::high_max,
        &Thresholds::s_min, &Thresholds::s_max, &Thresholds::v_min, &Thresholds::v_max}) {
    mean.*field = 0;
    for (const Thresholds& r : recent_) mean.*field += r.*field / recent_.size();
  }
  t_ = mean;
  learned_ = true;
}

void SkinClassifier::Forget() {
  learned_ = false;
  recent_.clear();
  pending_.clear();
  calls_ = 0;
}

}  // namespace handpose
