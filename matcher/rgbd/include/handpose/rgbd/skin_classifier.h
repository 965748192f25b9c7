// Which points of an RGB-D cloud are skin (Gil et al. 2014, section 3.2): the
// paper's fixed rules (5) sunlight and (6) artificial light on RGB, (7) on hue
// and saturation, and the adaptive thresholds (9)-(10) re-estimated every few
// frames from the hand's own points.
#pragma once

#include <cstdint>
#include <vector>

namespace handpose {

struct Hsv {
  float h = 0;  // degrees, [0, 360)
  float s = 0;  // [0, 1]
  float v = 0;  // [0, 1]
};
Hsv ToHsv(uint8_t r, uint8_t g, uint8_t b);  // eq. 8

bool SunlightRule(uint8_t r, uint8_t g, uint8_t b);    // eq. 5
bool ArtificialRule(uint8_t r, uint8_t g, uint8_t b);  // eq. 6
bool HueRule(const Hsv& c);                            // eq. 7

enum class SkinMode {
  // The paper: (5) or (6), and (7) until the hand's thresholds are learned,
  // (9)-(10) after. Skin too dark for (5) and (6) is never found.
  kPaper,
  // Any of (5), (6) and (7) proposes candidates until a hand is confirmed by
  // its shape ((7) finds dark skin, which (5) and (6) miss; (5) and (6) find a
  // palm's pale highlight, which (7) misses), then (9)-(10) learned from it,
  // with a brightness band, whatever the skin tone.
  kAdaptive,
};

class SkinClassifier {
 public:
  explicit SkinClassifier(SkinMode mode) : mode_(mode) {}
  bool IsSkin(uint8_t r, uint8_t g, uint8_t b) const;
  // The colours of a confirmed hand's points: every `kEvery` calls the
  // thresholds move to the mean of the last estimates (the paper: every three frames).
  void Learn(const std::vector<Hsv>& hand);
  // The hand was lost for long: back to the fixed rules.
  void Forget();
  bool learned() const { return learned_; }
  SkinMode mode() const { return mode_; }

  static constexpr int kEvery = 3;

 private:
  struct Thresholds {
    float low_min = 0, low_max = 0;      // hue band near 0 degrees (h_dm, h_ds)
    float high_min = 360, high_max = 0;  // hue band near 360 (h_um, h_us); empty when min > max
    float s_min = 0, s_max = 1;          // (10)
    float v_min = 0, v_max = 1;          // brightness (kAdaptive only)
  };
  SkinMode mode_;
  bool learned_ = false;
  Thresholds t_;
  std::vector<Thresholds> recent_;  // the estimates being averaged
  std::vector<Hsv> pending_;        // colours gathered since the last estimate
  int calls_ = 0;
};

}  // namespace handpose
