// The statistical extractor (hand_extractor.h). Per frame:
//  1. the frame's gain and white balance against the background: the median
//     ratio per channel away from the last hand (lighting changes, auto
//     exposure and white-balance drift);
//  2. per pixel, against the background's mean mu and noise sd: the brightness
//     distortion alpha = (I . mu) / (mu . mu) and the colour distortion
//     |I - alpha mu| (Horprasert et al., 1999). A shadow darkens (alpha down to
//     shadow_darkest) without changing colour: background. Colour distortion
//     above strong_sigmas x sd, much darker than a shadow or brighter than
//     `brighter`: hand ("strong"); above weak_sigmas x sd, somewhat brighter,
//     or the background's texture gone (a shadow keeps it, a hand hides it):
//     "weak". Over a dark background, whose colour means nothing, the plain
//     difference;
//  3. weak pixels need weak neighbours (noise), and are kept only in pieces
//     that hold a strong pixel (hysteresis): that recovers a hand over a
//     background of its own colour without letting noise in; small pieces
//     dropped, small holes filled;
//  4. the outline trimmed to where the hand covers half a pixel;
//  5. the background follows slow change outside the hand's box.
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/matcher/hand_extractor.h"

namespace handpose {
namespace {

class StatisticalExtractor : public HandExtractor {
 public:
  StatisticalExtractor(const ExtractorOptions& options, const BackgroundModel& background);
  ExtractionStats Extract(const cv::Mat& bgr, cv::Mat* mask) override;

 private:
  void Precompute(const cv::Mat& mean, const cv::Mat& spread);  // the per-pixel constants
  cv::Vec3f Gain(const cv::Mat& bgr);                           // frame / background, per channel
  void Classify(const cv::Mat& bgr, const cv::Vec3f& inverse_gain);  // into strong_, weak_
  void TextureChanged();  // into weak_f_: the background's texture is gone
  static void BoxMean(const cv::Mat& src, cv::Mat* dst);  // over the texture window
  void Connect(cv::Mat* mask);                            // hysteresis, small pieces, holes
  void TrimRim(cv::Mat* mask);                            // edge pixels less than half hand
  void Adapt(const cv::Mat& mask);                        // from the frame Classify saw

  static constexpr int kTrimPasses = 3, kAdaptRowStride = 4, kTextureWindow = 5,
                       kTextureReach = 24;  // pixels round the last hand

  ExtractorOptions o_;
  cv::Size size_;
  // Per pixel, planar for the inner loop: the background mean's channels (they
  // adapt), 1 / (mu . mu), the squared thresholds, the brightness margin, and
  // whether it is dark.
  std::vector<float> mb_, mg_, mr_, inv_mm_, strong2_, weak2_, bright_margin_, dark_;
  std::array<cv::Mat, 3> planes_, channels_;  // the frame's channels, 8-bit and gained float
  cv::Mat strong_f_, weak_f_;
  // Brightness for the texture cue: the frame's, squared, times the
  // background's; their window means; the background's brightness, window mean
  // and variance.
  cv::Mat lum_, lum2_, lum_bg_, mean_i_, mean_ii_, mean_ib_;
  cv::Mat bg_lum_, bg_lum_mean_, bg_lum_var_;
  cv::Mat strong_, weak_, labels_;
  std::vector<std::vector<cv::Point>> small_holes_;  // Connect's, reused
  std::vector<int> area_;                            // per label
  std::vector<uint8_t> seeded_;            // per label: holds a strong pixel (then: kept, 255)
  cv::Mat distance_, local_max_, before_;  // squared colour distance to the background, its 5x5 max
  cv::Rect last_box_;                      // the hand's box in the last frame (empty: none)
  int phase_ = 0;                          // the first row Adapt updates next
  std::array<std::vector<float>, 3> ratios_;  // Gain's samples, reused
};

StatisticalExtractor::StatisticalExtractor(const ExtractorOptions& options,
                                           const BackgroundModel& background)
    : o_(options), size_(background.size()) {
  Precompute(background.Mean(), background.Spread());
}

void StatisticalExtractor::Precompute(const cv::Mat& mean, const cv::Mat& spread) {
  cv::transform(mean, bg_lum_, cv::Matx13f(0.114f, 0.587f, 0.299f));
  BoxMean(bg_lum_, &bg_lum_mean_);
  BoxMean(bg_lum_.mul(bg_lum_), &bg_lum_var_);
  bg_lum_var_ -= bg_lum_mean_.mul(bg_lum_mean_);
  const size_t n = static_cast<size_t>(size_.area());
  for (auto* v : {&mb_, &mg_, &mr_, &inv_mm_, &strong2_, &weak2_, &bright_margin_, &dark_}) {
    v->resize(n);
  }
  for (int y = 0; y < size_.height; ++y) {
    const cv::Vec3f* m = mean.ptr<cv::Vec3f>(y);
    const float* sd = spread.ptr<float>(y);
    for (int x = 0; x < size_.width; ++x) {
      const size_t i = static_cast<size_t>(y) * size_.width + x;
      mb_[i] = m[x][0];
      mg_[i] = m[x][1];
      mr_[i] = m[x][2];
      const float mm = m[x].dot(m[x]);
      const float noise = std::max(sd[x], static_cast<float>(o_.noise_floor));
      const float level = (m[x][0] + m[x][1] + m[x][2]) / 3;
      dark_[i] = level < o_.dark_background ? 1.0f : 0.0f;
      inv_mm_[i] = 1.0f / (mm + 1.0f);
      strong2_[i] = static_cast<float>(o_.strong_sigmas * o_.strong_sigmas) * noise * noise;
      weak2_[i] = static_cast<float>(o_.weak_sigmas * o_.weak_sigmas) * noise * noise;
      // alpha - 1 above this is a brightening beyond the noise (weak evidence).
      bright_margin_[i] = static_cast<float>(o_.weak_sigmas) * noise / std::sqrt(mm / 3 + 1.0f);
    }
  }
}

cv::Vec3f StatisticalExtractor::Gain(const cv::Mat& bgr) {
  // The median ratio per channel over every 4th pixel of every 4th row, away
  // from the last hand and neither saturated nor black: a median, so that a
  // hand (or any object) covering less than half the image does not move it.
  const cv::Rect away =
      last_box_.empty() ? cv::Rect() : (last_box_ + cv::Size(16, 16) - cv::Point(8, 8));
  for (auto& r : ratios_) r.clear();
  for (int y = 2; y < size_.height; y += 4) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const size_t row = static_cast<size_t>(y) * size_.width;
    for (int x = 2; x < size_.width; x += 4) {
      if (away.contains({x, y})) continue;
      const cv::Vec3b& v = p[x];
      const float m[3] = {mb_[row + x], mg_[row + x], mr_[row + x]};
      if (v[0] > 250 || v[1] > 250 || v[2] > 250 || m[0] < 10 || m[1] < 10 || m[2] < 10) {
        continue;
      }
      for (int c = 0; c < 3; ++c) ratios_[c].push_back(v[c] / m[c]);
    }
  }
  cv::Vec3f g(1, 1, 1);
  for (int c = 0; c < 3; ++c) {
    std::vector<float>& r = ratios_[c];
    if (r.size() < 50) continue;  // too little background seen: assume no change
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    g[c] = std::clamp(r[r.size() / 2], 0.3f, 3.0f);
  }
  return g;
}

void StatisticalExtractor::Classify(const cv::Mat& bgr, const cv::Vec3f& ig) {
  // Planar floats in and out, so that the loop below vectorises; OpenCV's
  // conversions around it are vectorised too.
  cv::split(bgr, planes_.data());
  for (int c = 0; c < 3; ++c) planes_[c].convertTo(channels_[c], CV_32F, ig[c]);
  strong_f_.create(size_, CV_32FC1);
  weak_f_.create(size_, CV_32FC1);
  distance_.create(size_, CV_32FC1);
  const float shadow = static_cast<float>(o_.shadow_darkest);
  const float brighter = static_cast<float>(o_.brighter);
  const int n = size_.area();
  const float *pb = channels_[0].ptr<float>(), *pg = channels_[1].ptr<float>(),
              *pr = channels_[2].ptr<float>();
  float* __restrict s = strong_f_.ptr<float>();
  float* __restrict w = weak_f_.ptr<float>();
  float* __restrict d = distance_.ptr<float>();
  const float *mb = mb_.data(), *mg = mg_.data(), *mr = mr_.data(), *imm = inv_mm_.data();
  const float *t2s = strong2_.data(), *t2w = weak2_.data(), *bm = bright_margin_.data();
  const float* dark = dark_.data();
  lum_.create(size_, CV_32FC1);
  lum2_.create(size_, CV_32FC1);
  lum_bg_.create(size_, CV_32FC1);
  float* __restrict gi = lum_.ptr<float>();
  float* __restrict gii = lum2_.ptr<float>();
  float* __restrict gib = lum_bg_.ptr<float>();
  const float* bg_lum = bg_lum_.ptr<float>();
  // OpenCV's portable SIMD (SSE, NEON, AVX2 as built); the same arithmetic as
  // the scalar tail.
  int i = 0;
#if CV_SIMD
  const cv::v_float32 one = cv::vx_setall_f32(1), full = cv::vx_setall_f32(255);
  const cv::v_float32 vshadow = cv::vx_setall_f32(shadow), vbright = cv::vx_setall_f32(brighter);
  const cv::v_float32 kb = cv::vx_setall_f32(0.114f), kg = cv::vx_setall_f32(0.587f),
                      kr = cv::vx_setall_f32(0.299f);
  for (; i + cv::v_float32::nlanes <= n; i += cv::v_float32::nlanes) {
    const cv::v_float32 b = cv::vx_load(pb + i), g = cv::vx_load(pg + i), r = cv::vx_load(pr + i);
    const cv::v_float32 ub = cv::vx_load(mb + i), ug = cv::vx_load(mg + i),
                        ur = cv::vx_load(mr + i);
    const cv::v_float32 raw = (b * ub + g * ug + r * ur) * cv::vx_load(imm + i);
    const cv::v_float32 alpha = raw + cv::vx_load(dark + i) * (one - raw);
    const cv::v_float32 db = b - alpha * ub, dg = g - alpha * ug, dr = r - alpha * ur;
    const cv::v_float32 cd2 = db * db + dg * dg + dr * dr;
    const cv::v_float32 eb = b - ub, eg = g - ug, er = r - ur;
    cv::v_store(d + i, eb * eb + eg * eg + er * er);
    const cv::v_float32 lum = b * kb + g * kg + r * kr;
    cv::v_store(gi + i, lum);
    cv::v_store(gii + i, lum * lum);
    cv::v_store(gib + i, lum * cv::vx_load(bg_lum + i));
    const cv::v_float32 strong =
        (cd2 > cv::vx_load(t2s + i)) | (alpha < vshadow) | (alpha > vbright);
    const cv::v_float32 weak =
        strong | (cd2 > cv::vx_load(t2w + i)) | ((alpha - one) > cv::vx_load(bm + i));
    cv::v_store(s + i, strong & full);
    cv::v_store(w + i, weak & full);
  }
#endif
  for (; i < n; ++i) {
    const float b = pb[i], g = pg[i], r = pr[i];
    const float raw = (b * mb[i] + g * mg[i] + r * mr[i]) * imm[i];
    const float alpha = raw + dark[i] * (1.0f - raw);
    const float db = b - alpha * mb[i], dg = g - alpha * mg[i], dr = r - alpha * mr[i];
    const float cd2 = db * db + dg * dg + dr * dr;
    const float eb = b - mb[i], eg = g - mg[i], er = r - mr[i];
    d[i] = eb * eb + eg * eg + er * er;
    const float lum = b * 0.114f + g * 0.587f + r * 0.299f;
    gi[i] = lum;
    gii[i] = lum * lum;
    gib[i] = lum * bg_lum[i];
    const bool strong = cd2 > t2s[i] || alpha < shadow || alpha > brighter;
    const bool weak = strong || cd2 > t2w[i] || alpha - 1.0f > bm[i];
    s[i] = strong ? 255.0f : 0.0f;
    w[i] = weak ? 255.0f : 0.0f;
  }
  TextureChanged();
  strong_f_.convertTo(strong_, CV_8U);
  weak_f_.convertTo(weak_, CV_8U);
}

void StatisticalExtractor::TextureChanged() {
  // Where the background is textured, a shadow keeps its texture and a hand
  // hides it: a low normalised correlation of brightness over a window is weak
  // evidence of the hand even where the colour says "a shadow" (a dark hand
  // over a light surface of its own hue). Near the last hand only (its
  // shadow is there too), and over the whole frame while there is none.
  const cv::Rect near = last_box_.empty()
                            ? cv::Rect({}, size_)
                            : (last_box_ + cv::Size(2 * kTextureReach, 2 * kTextureReach) -
                               cv::Point(kTextureReach, kTextureReach)) &
                                  cv::Rect({}, size_);
  BoxMean(lum_(near), &mean_i_);
  BoxMean(lum2_(near), &mean_ii_);
  BoxMean(lum_bg_(near), &mean_ib_);
  const float min_var = static_cast<float>(o_.texture_min_sd * o_.texture_min_sd);
  const float max_ncc = static_cast<float>(o_.texture_max_correlation);
  for (int y = 0; y < near.height; ++y) {
    const float *mi = mean_i_.ptr<float>(y), *mii = mean_ii_.ptr<float>(y),
                *mib = mean_ib_.ptr<float>(y);
    const float* mb = bg_lum_mean_.ptr<float>(near.y + y) + near.x;
    const float* vb = bg_lum_var_.ptr<float>(near.y + y) + near.x;
    float* w = weak_f_.ptr<float>(near.y + y) + near.x;
    for (int x = 0; x < near.width; ++x) {
      if (vb[x] < min_var) continue;  // a plain background: nothing to tell
      const float vi = mii[x] - mi[x] * mi[x];
      const float cov = mib[x] - mi[x] * mb[x];
      // ncc < max_ncc, without a root or a division: cov < max * sqrt(vi * vb).
      const float bound = max_ncc * max_ncc * std::max(vi, 0.0f) * vb[x];
      if (cov <= 0 || cov * cov < bound) w[x] = 255.0f;
    }
  }
}

void StatisticalExtractor::BoxMean(const cv::Mat& src, cv::Mat* dst) {
  // Separable: three times faster than cv::blur on floats with this OpenCV.
  static const cv::Mat kernel = cv::Mat::ones(1, kTextureWindow, CV_32F) / kTextureWindow;
  cv::sepFilter2D(src, *dst, CV_32F, kernel, kernel.t());
}

void StatisticalExtractor::Connect(cv::Mat* mask) {
  // A weak pixel needs weak neighbours (a 3x3 majority): noise makes lone weak
  // pixels, which would otherwise chain onto the hand's outline.
  cv::medianBlur(weak_, weak_, 3);
  cv::bitwise_or(weak_, strong_, weak_);
  // Weak pieces that are big enough and hold a strong pixel are the hand: two
  // passes over the labels, whatever the number of pieces (noise makes many).
  const int n = cv::connectedComponents(weak_, labels_, 8, CV_32S,
                                        cv::CCL_BBDT);  // the fastest here by 3x
  area_.assign(n, 0);
  seeded_.assign(n, 0);
  for (int y = 0; y < size_.height; ++y) {
    const int* l = labels_.ptr<int>(y);
    const uint8_t* s = strong_.ptr<uint8_t>(y);
    for (int x = 0; x < size_.width; ++x) {
      ++area_[l[x]];
      seeded_[l[x]] |= s[x];
    }
  }
  for (int i = 0; i < n; ++i) seeded_[i] = i > 0 && seeded_[i] && area_[i] >= o_.min_area ? 255 : 0;
  mask->create(size_, CV_8UC1);
  for (int y = 0; y < size_.height; ++y) {
    const int* l = labels_.ptr<int>(y);
    uint8_t* m = mask->ptr<uint8_t>(y);
    for (int x = 0; x < size_.width; ++x) m[x] = seeded_[l[x]];
  }
  const cv::Rect all = cv::boundingRect(*mask);  // the box of what is kept
  if (o_.fill_holes <= 0) return;
  // Holes: background pieces enclosed by the mask, filled when small (a finger
  // crossing a background of its own colour), left when large (the gap of a pinch).
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  if (all.empty()) return;
  cv::Mat kept = (*mask)(all);
  cv::findContours(kept, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  small_holes_.clear();
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] < 0) continue;  // an outer contour
    if (cv::contourArea(contours[i]) <= o_.fill_holes) small_holes_.push_back(contours[i]);
  }
  // All at once: a call per hole costs a pass over the image each.
  if (!small_holes_.empty()) cv::drawContours(kept, small_holes_, -1, 255, cv::FILLED);
}

void StatisticalExtractor::TrimRim(cv::Mat* mask) {
  // An edge pixel mixes hand and background (anti-aliasing, blur, the sensor's
  // footprint, JPEG ringing); the weak threshold takes it in at a small share
  // of hand. Keep it only when it is at least half as far from the background
  // as the nearest pixels of the hand, so that the outline lies where the hand
  // covers half the pixel, as in a rendered silhouette. A few passes, as
  // ringing and blur reach a few pixels out.
  const cv::Rect box = cv::boundingRect(*mask);
  if (box.empty()) return;
  const cv::Rect roi = (box + cv::Size(4, 4) - cv::Point(2, 2)) & cv::Rect({}, size_);
  cv::dilate(distance_(roi), local_max_, cv::Mat::ones(5, 5, CV_8UC1));
  const int w = size_.width, h = size_.height;
  for (int pass = 0; pass < kTrimPasses; ++pass) {
    mask->copyTo(before_);  // edges are those of the mask before the pass
    bool trimmed = false;
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
      uint8_t* out = mask->ptr<uint8_t>(y);
      const uint8_t* m = before_.ptr<uint8_t>(y);
      const uint8_t* up = before_.ptr<uint8_t>(std::max(y - 1, 0));
      const uint8_t* down = before_.ptr<uint8_t>(std::min(y + 1, h - 1));
      const float* d = distance_.ptr<float>(y);
      const float* lm = local_max_.ptr<float>(y - roi.y) - roi.x;
      for (int x = roi.x; x < roi.x + roi.width; ++x) {
        if (m[x] == 0) continue;
        const bool edge =
            up[x] == 0 || down[x] == 0 || (x > 0 && m[x - 1] == 0) || (x + 1 < w && m[x + 1] == 0);
        // Squared distances: half the distance is a quarter of its square.
        if (edge && d[x] < 0.25f * lm[x]) out[x] = 0, trimmed = true;
      }
    }
    if (!trimmed) return;
  }
}

void StatisticalExtractor::Adapt(const cv::Mat& mask) {
  last_box_ = cv::boundingRect(mask);
  if (o_.adapt_rate <= 0) return;
  // A quarter of the rows a frame, in turn: the background changes slowly, and
  // this is the extractor's costliest loop when done whole.
  phase_ = (phase_ + 1) % kAdaptRowStride;
  const cv::Rect hand =
      last_box_.empty() ? cv::Rect() : last_box_ + cv::Size(8, 8) - cv::Point(4, 4);
  const float a = static_cast<float>(o_.adapt_rate);
  const int width = size_.width;
  for (int y = phase_; y < size_.height; y += kAdaptRowStride) {
    const bool row_has_hand = y >= hand.y && y < hand.y + hand.height;
    const int skip_from = row_has_hand ? std::clamp(hand.x, 0, width) : width;
    const int skip_to = row_has_hand ? std::clamp(hand.x + hand.width, 0, width) : width;
    const size_t row = static_cast<size_t>(y) * width;
    const float *cb = channels_[0].ptr<float>(y), *cg = channels_[1].ptr<float>(y),
                *cr = channels_[2].ptr<float>(y);
    float *mb = &mb_[row], *mg = &mg_[row], *mr = &mr_[row], *imm = &inv_mm_[row];
    for (const auto& [from, to] : {std::pair{0, skip_from}, std::pair{skip_to, width}}) {
      for (int x = from; x < to; ++x) {
        mb[x] += a * (cb[x] - mb[x]);
        mg[x] += a * (cg[x] - mg[x]);
        mr[x] += a * (cr[x] - mr[x]);
        imm[x] = 1.0f / (mb[x] * mb[x] + mg[x] * mg[x] + mr[x] * mr[x] + 1.0f);
      }
    }
  }
}

ExtractionStats StatisticalExtractor::Extract(const cv::Mat& bgr, cv::Mat* mask) {
  CheckFrame(bgr, size_);
  const cv::Vec3f gain = Gain(bgr);
  const cv::Vec3f inverse(1 / gain[0], 1 / gain[1], 1 / gain[2]);
  Classify(bgr, inverse);
  Connect(mask);
  TrimRim(mask);
  Adapt(*mask);
  ExtractionStats stats;
  // Green weighs most in brightness; the gate (view_plausibility.h) reads this.
  stats.brightness_ratio = 0.11 * gain[0] + 0.59 * gain[1] + 0.3 * gain[2];
  return stats;
}

}  // namespace

std::unique_ptr<HandExtractor> MakeStatisticalExtractor(const ExtractorOptions& options,
                                                        const BackgroundModel& background) {
  return std::make_unique<StatisticalExtractor>(options, background);
}

}  // namespace handpose
