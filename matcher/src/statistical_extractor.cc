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
// Once a hand is found, steps 2-4 work in its box grown by a reach a side
// (Tracked(): the side's last move outwards twice over, between kMinReach and
// kMaxReach pixels; a side that moved in or stayed needs the least): a hand
// and forearm fill about a third of the frame, so this is three to five times
// less work. When the hand reaches the region's edge (it moved fast, or
// something joined it), the region with those sides moved kMaxReach past what
// was found is done; when the hand reaches that one's edge too, or nothing is
// found, the frame is done again whole. Every kFullFrameEvery frames it is
// done whole anyway, so that the hand is found again wherever it went. A last hand
// whose box touches no border of the frame has lost its forearm (a gap at
// the wrist, a sleeve of the background's colour): the region round it would
// never take the forearm back, so the next frame is done whole too.
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <span>
#include <vector>

#include "extraction_kernels.h"
#include "handpose/core/error.h"
#include "handpose/features/run_pieces.h"
#include "handpose/matcher/hand_extractor.h"

namespace handpose {
namespace {

cv::Rect Grown(const cv::Rect& r, int by) {
  return r + cv::Size(2 * by, 2 * by) - cv::Point(by, by);
}

// How far each side (left, top, right, bottom) of box `from` moved outwards
// to box `to` (negative: inwards); `none` for each when either box is empty
// (nothing to go by).
std::array<int, 4> OutwardMoves(const cv::Rect& from, const cv::Rect& to, int none) {
  if (from.empty() || to.empty()) return {none, none, none, none};
  return {from.x - to.x, from.y - to.y, to.br().x - from.br().x, to.br().y - from.br().y};
}

// The top-left `size` of a frame-sized buffer: the regions worked on change
// size every frame, and reallocating costs more than the work (page faults).
cv::Mat Head(const cv::Mat& buffer, cv::Size size) { return buffer(cv::Rect({}, size)); }

// Asks for the cache lines of n bytes from p, ahead of their use.
void Prefetch(const uint8_t* p, int n) {
  for (int b = 0; b < n; b += 64) __builtin_prefetch(p + b);
}

class StatisticalExtractor : public HandExtractor {
 public:
  StatisticalExtractor(const ExtractorOptions& options, const BackgroundModel& background);
  ExtractionStats Extract(const cv::Mat& bgr, cv::Mat* mask) override;

 private:
  void Precompute(const cv::Mat& mean, const cv::Mat& spread);  // the per-pixel constants
  cv::Vec3f Gain(const cv::Mat& bgr);                           // frame / background, per channel
  // Steps 2-4 in `region`: the mask, zero outside it. The tests of `done`
  // (work_ of a smaller region of this frame, segmented before) are kept.
  void Segment(const cv::Mat& bgr, const cv::Vec3f& inverse_gain, const cv::Rect& region,
               cv::Mat* mask, const cv::Rect& done = {});
  // Into strong_, weak_, distance_ and brightness_ over work_ but `done`.
  void Classify(const cv::Mat& bgr, const cv::Vec3f& inverse_gain, const cv::Rect& done);
  void TextureChanged();                            // into weak_: the background's texture is gone
  void Connect(const cv::Mat& bgr, cv::Mat* mask);  // hysteresis, small pieces, holes
  // When the mask's largest piece touches no border of the frame and a piece
  // that does comes within 2 * kBridgeGap of it, the gap between them is
  // closed where it is near both: a wrist over a background of its own colour
  // cuts the hand from its forearm, and a hand always comes with one.
  void BridgeToForearm(cv::Mat* mask);
  bool OnFrameBorder(const cv::Rect& box) const {
    return box.x == 0 || box.y == 0 || box.br().x == size_.width || box.br().y == size_.height;
  }
  // Into the mask: holes_ (FindHoles of the kept pieces) that are small or
  // HandColouredHole.
  void FillHoles(const cv::Mat& bgr, cv::Mat* mask);
  // The frame inside a hole of the mask (its box and runs) has the colour of
  // the mask's pixels round it: the hand over a background of its own
  // colour, not a gap.
  bool HandColouredHole(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& box,
                        std::span<const PixelRun> runs);
  void TrimRim(const cv::Mat& bgr, const cv::Vec3f& inverse_gain,
               cv::Mat* mask);  // edge pixels less than half hand
  // The share of p's colour that is the hand's (0: its background's, 1: the
  // colour of the core within 2 pixels, core_sums_); NaN when nothing tells
  // (no core nearby, or the hand's colour there is its background's).
  float HandShare(const cv::Mat& bgr, const cv::Vec3f& inverse_gain, cv::Point p) const;
  // The band of the kept box that row y is in (TrimRim's windows).
  int TrimBand(int y) const { return (y - kept_box_.y) >> band_shift_; }
  void TrimBands();  // into trim_bands_ and band_shift_
  // Per side (left, top, right, bottom): the hand comes near that inner edge of region_.
  std::array<bool, 4> ReachedSides() const;
  bool ReachesEdge() const {
    const std::array<bool, 4> r = ReachedSides();
    return r[0] || r[1] || r[2] || r[3];
  }
  cv::Rect Outgrown() const;  // region_, every side the hand reached kMaxReach past it
  // The region round last_box_ worked on: each side grown by twice its last
  // move outwards, within [kMinReach, kMaxReach].
  cv::Rect Tracked() const;
  void Adapt(const cv::Mat& bgr, const cv::Vec3f& inverse_gain);  // away from last_box_
  int GainColumns() const { return (size_.width + gain_stride_ / 2 - 1) / gain_stride_; }

  static constexpr float kRimShare = 0.45f;     // TrimRim's: of the window's largest distance
  static constexpr float kMinHandShare = 0.5f;  // TrimRim's: of the core's colour
  static constexpr float kMinContrast = 8.0f;   // HandShare's: core - background, in noise sd
  // HandColouredHole's largest difference of mean colours (8-bit units, about
  // four times a webcam's noise): the tuning seed's clutter gains, pinch gaps
  // (whose background differs from the hand) stay.
  static constexpr double kHoleColourMatch = 12.0;
  static constexpr int kTrimPasses = 3;  // TrimRim's
  // TrimRim's core sums are computed band by band of kTrimBandRows rows,
  // each over the columns the mask spans in it; a power of two, as TrimBand
  // is asked for each faint candidate.
  static constexpr int kTrimBandShift = 5;
  static constexpr int kTrimBandRows = 1 << kTrimBandShift;
  // Bands are used when their work is at most this share of the box's: each
  // costs a call of every kernel and its sums' overlap.
  static constexpr double kMaxBandShare = 0.7;
  static constexpr uint8_t kQueued = 254;    // TrimRim's mark of a queued candidate (set)
  static constexpr int kAdaptRowStride = 8;  // Adapt updates every 8th row a frame
  static constexpr int kTextureRadius = WindowSums::kRadius;  // the texture window's
  // Gain's samples: a grid of about this many, whatever the frame's size (a
  // median of a few hundred is steady to a fraction of a grey level).
  static constexpr double kGainSamples = 300;
  // Pixels round the last hand worked on: a hand at rest needs only the
  // texture window and the trim's reach round it; the most a hand moving fast
  // needs before a frame is done again whole (ReachesEdge).
  static constexpr int kMinReach = 8, kMaxReach = 24;
  static constexpr int kEdgeClearance = 4;    // the hand keeps this far from the region's edge
  static constexpr int kFullFrameEvery = 15;  // frames
  static constexpr int kBridgeGap = 6;        // BridgeToForearm's: half the widest gap closed
  // Classify asks for the frame's row this far ahead of the one it tests: a
  // frame fresh from the camera or the decoder is in memory, not in the cache,
  // and the region's rows are too short for the hardware to see a stream.
  static constexpr int kPrefetchRows = 4;

  ExtractorOptions o_;
  cv::Size size_;
  int gain_stride_;  // pixels between Gain's samples, both ways
  // Per pixel, planar for the inner loop: the background mean's channels
  // (they adapt); the noise variance; the brightness margin.
  std::vector<float> mb_, mg_, mr_, noise2_, bright_margin_;
  // The mean at Gain's samples (kept with mb_.. by Adapt): a few kilobytes
  // rather than a cache line per sample of the arrays above.
  std::vector<cv::Vec3f> gain_grid_;
  std::array<std::vector<float>, 3> ratios_;  // Gain's samples, reused
  std::vector<float> spare_;                  // Gain's median's

  RunPieces final_pieces_;             // BridgeToForearm's: the pieces of the trimmed mask
  std::vector<cv::Rect> piece_boxes_;  // and their boxes (frame coordinates)
  cv::Rect region_;                    // where the frame is segmented
  cv::Rect work_;  // region_ with the texture window and the 3x3 median round it
  // Frame-sized buffers, valid over work_ (majority_: region-sized at their
  // top left): strong and weak evidence, the squared colour distance to the
  // background, the frame's brightness.
  cv::Mat strong_, weak_, distance_, brightness_, majority_;
  // TrimRim's, per band of kTrimBandRows rows of the kept box (TrimBand()):
  // the mask two pixels in from its outline (the core) and its sums round
  // each pixel.
  std::vector<CoreWindowSums> core_sums_;
  std::vector<cv::Rect> trim_bands_;  // TrimBands's: per band, the mask's columns (or empty)
  int band_shift_ = kTrimBandShift;   // and log2 of their rows (16 when one band: the box)
  std::vector<cv::Point> candidates_, band_outline_, faint_, trimmed_;  // TrimRim's, reused
  std::vector<float> nearby_;  // TrimRim's: the largest distance_ round each candidate
  // The background's brightness, its window mean and variance; where it is textured.
  cv::Mat bg_lum_, bg_lum_mean_, bg_lum_var_;
  cv::Rect textured_box_;

  RunPieces pieces_;                 // Connect's: the pieces of weak evidence
  std::vector<PixelRun> kept_runs_;  // Connect's: those kept, frame coordinates
  std::vector<uint8_t> seeded_;      // per piece: holds a strong pixel (then: kept, 255)
  Holes holes_;                      // FillHoles's: the background the kept pieces enclose
  cv::Mat near_hole_;                // HandColouredHole's (frame-sized)
  cv::Rect hand_box_, kept_box_;     // the largest kept piece's box; that of all kept
  cv::Rect last_box_;                // hand_box_ of the last frame (empty: none)
  // Pixels each side of the hand's box moved outwards last (Tracked()).
  std::array<int, 4> last_moves_ = {kMaxReach, kMaxReach, kMaxReach, kMaxReach};
  int phase_ = 0;              // the first row Adapt updates next
  int frames_since_full_ = 0;  // frames since one was segmented whole
};

StatisticalExtractor::StatisticalExtractor(const ExtractorOptions& options,
                                           const BackgroundModel& background)
    : o_(options),
      size_(background.size()),
      gain_stride_(
          std::max(1, static_cast<int>(std::lround(std::sqrt(size_.area() / kGainSamples))))) {
  Precompute(background.Mean(), background.Spread());
  for (cv::Mat* m : {&distance_, &brightness_}) m->create(size_, CV_32FC1);
  for (cv::Mat* m : {&strong_, &weak_, &majority_, &near_hole_}) m->create(size_, CV_8UC1);
  // At their largest once here: grown as the hand's box grows, they would
  // fault their pages in again each time.
  const int bands = (size_.height + kTrimBandRows - 1) / kTrimBandRows;
  core_sums_.resize(bands);
  // A band's sums reach 2 rows past it; the first may be the whole box.
  core_sums_[0].Reserve(size_);
  for (int i = 1; i < bands; ++i) core_sums_[i].Reserve({size_.width, kTrimBandRows + 4});
}

void StatisticalExtractor::Precompute(const cv::Mat& mean, const cv::Mat& spread) {
  cv::transform(mean, bg_lum_, cv::Matx13f(0.114f, 0.587f, 0.299f));
  // The frame's window sums (WindowSums) repeat the frame's edge: so do these.
  const cv::Size window(2 * kTextureRadius + 1, 2 * kTextureRadius + 1);
  cv::boxFilter(bg_lum_, bg_lum_mean_, CV_32F, window, {-1, -1}, true, cv::BORDER_REPLICATE);
  cv::boxFilter(bg_lum_.mul(bg_lum_), bg_lum_var_, CV_32F, window, {-1, -1}, true,
                cv::BORDER_REPLICATE);
  bg_lum_var_ -= bg_lum_mean_.mul(bg_lum_mean_);
  textured_box_ = cv::boundingRect(bg_lum_var_ >= o_.texture_min_sd * o_.texture_min_sd);
  const size_t n = static_cast<size_t>(size_.area());
  for (auto* v : {&mb_, &mg_, &mr_, &noise2_, &bright_margin_}) v->resize(n);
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
      noise2_[i] = noise * noise;
      // alpha - 1 above this is a brightening beyond the noise (weak evidence).
      bright_margin_[i] = static_cast<float>(o_.weak_sigmas) * noise / std::sqrt(mm / 3 + 1.0f);
    }
  }
  for (int y = gain_stride_ / 2; y < size_.height; y += gain_stride_) {
    for (int x = gain_stride_ / 2; x < size_.width; x += gain_stride_) {
      gain_grid_.push_back(mean.at<cv::Vec3f>(y, x));
    }
  }
}

cv::Vec3f StatisticalExtractor::Gain(const cv::Mat& bgr) {
  // The median ratio per channel over a sparse grid of pixels away from the
  // last hand, neither saturated nor black: a median, so that a hand (or any
  // object) covering less than half the image does not move it.
  const cv::Rect away = last_box_.empty() ? cv::Rect() : Grown(last_box_, 8);
  for (auto& r : ratios_) r.clear();
  // The samples are a cache line each, and a frame fresh from the camera or
  // the decoder is in memory, not in the cache: all asked for at once first.
  for (int y = gain_stride_ / 2; y < size_.height; y += gain_stride_) {
    const uint8_t* row = bgr.ptr<uint8_t>(y);
    for (int x = gain_stride_ / 2; x < size_.width; x += gain_stride_) {
      __builtin_prefetch(row + 3 * x);
    }
  }
  const cv::Vec3f* m = gain_grid_.data();
  for (int y = gain_stride_ / 2; y < size_.height; y += gain_stride_) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    for (int x = gain_stride_ / 2; x < size_.width; x += gain_stride_, ++m) {
      if (away.contains({x, y})) continue;
      const cv::Vec3b& v = p[x];
      if (v[0] > 250 || v[1] > 250 || v[2] > 250 || (*m)[0] < 10 || (*m)[1] < 10 || (*m)[2] < 10) {
        continue;
      }
      for (int c = 0; c < 3; ++c) ratios_[c].push_back(v[c] / (*m)[c]);
    }
  }
  cv::Vec3f g(1, 1, 1);
  for (int c = 0; c < 3; ++c) {
    std::vector<float>& r = ratios_[c];
    if (r.size() < 50) continue;  // too little background seen: assume no change
    g[c] = std::clamp(KthSmallest(&r, r.size() / 2, &spare_), 0.3f, 3.0f);
  }
  return g;
}

void StatisticalExtractor::Classify(const cv::Mat& bgr, const cv::Vec3f& ig, const cv::Rect& done) {
  // The background's planar floats, so that the loop vectorises; 8-bit evidence out.
  ColourTest test;
  test.shadow = static_cast<float>(o_.shadow_darkest);
  test.brighter = static_cast<float>(o_.brighter);
  test.strong2 = static_cast<float>(o_.strong_sigmas * o_.strong_sigmas);
  test.weak2 = static_cast<float>(o_.weak_sigmas * o_.weak_sigmas);
  // Over a background this dark (the sum of its channels) colour means nothing.
  test.dark3 = static_cast<float>(3 * o_.dark_background);
  const auto classify = [&](int y, int from, int to) {
    if (to <= from) return;
    const size_t at = static_cast<size_t>(y) * size_.width + from;
    ClassifyRow(to - from, bgr.ptr<uint8_t>(y) + 3 * from, ig, &mb_[at], &mg_[at], &mr_[at],
                &noise2_[at], &bright_margin_[at], test, strong_.ptr<uint8_t>(y) + from,
                weak_.ptr<uint8_t>(y) + from, distance_.ptr<float>(y) + from,
                brightness_.ptr<float>(y) + from);
  };
  for (int y = work_.y; y < work_.br().y; ++y) {
    if (y + kPrefetchRows < work_.br().y) {
      Prefetch(bgr.ptr<uint8_t>(y + kPrefetchRows) + 3 * work_.x, 3 * work_.width);
    }
    if (y >= done.y && y < done.br().y) {  // round what is done
      classify(y, work_.x, done.x);
      classify(y, done.br().x, work_.br().x);
    } else {
      classify(y, work_.x, work_.br().x);
    }
  }
  // The texture test's region is the same round the last hand however large
  // the region is, so with a part done its results are in weak_ already.
  if (done.empty()) TextureChanged();
}

void StatisticalExtractor::TextureChanged() {
  // Where the background is textured, a shadow keeps its texture and a hand
  // hides it: a low normalised correlation of brightness over a window is weak
  // evidence of the hand even where the colour says "a shadow" (a dark hand
  // over a light surface of its own hue). Near the last hand only (its
  // shadow is there too), and over the whole region while there is none.
  const cv::Rect near = (last_box_.empty() ? region_ : Tracked() & region_) & textured_box_;
  if (near.empty()) return;
  WindowSums window(brightness_, bg_lum_, near, work_);
  const float per_pixel = 1.0f / ((2 * kTextureRadius + 1) * (2 * kTextureRadius + 1));
  const float min_var = static_cast<float>(o_.texture_min_sd * o_.texture_min_sd);
  const float max_ncc2 =
      static_cast<float>(o_.texture_max_correlation * o_.texture_max_correlation);
  for (int y = near.y; y < near.br().y; ++y) {
    const WindowSums::Columns columns = window.NextColumns();
    const float* mb = bg_lum_mean_.ptr<float>(y) + near.x;
    const float* vb = bg_lum_var_.ptr<float>(y) + near.x;
    uint8_t* w = weak_.ptr<uint8_t>(y) + near.x;
    TextureHiddenRow(near.width, columns, mb, vb, per_pixel, min_var, max_ncc2, w);
  }
}

void StatisticalExtractor::Connect(const cv::Mat& bgr, cv::Mat* mask) {
  // A weak pixel needs weak neighbours (a 3x3 majority): noise makes lone weak
  // pixels, which would otherwise chain onto the hand's outline.
  cv::Mat majority = Head(majority_, region_.size());
  MedianOrSeed(weak_, strong_, region_, &majority);
  // Weak pieces that are big enough and hold a strong pixel are the hand.
  FindRunPieces(majority, &pieces_);
  seeded_.assign(pieces_.count(), 0);
  for (const PixelRun& run : pieces_.runs) {
    const uint8_t* s = strong_.ptr<uint8_t>(region_.y + run.y) + region_.x;
    seeded_[run.piece] |= std::accumulate(s + run.from, s + run.to, uint8_t{0}, std::bit_or<>());
  }
  int hand = -1;  // the largest kept piece (-1: none); ties to the first in raster order
  for (int i = 0; i < pieces_.count(); ++i) {
    seeded_[i] = seeded_[i] && pieces_.area[i] >= o_.min_area ? 255 : 0;
    if (seeded_[i] && (hand < 0 || pieces_.area[i] > pieces_.area[hand])) hand = i;
  }
  mask->create(size_, CV_8UC1);
  mask->setTo(0);
  hand_box_ = kept_box_ = {};
  kept_runs_.clear();
  for (const PixelRun& run : pieces_.runs) {
    if (!seeded_[run.piece]) continue;
    const cv::Rect r(region_.x + run.from, region_.y + run.y, run.to - run.from, 1);
    uint8_t* row = mask->ptr<uint8_t>(r.y);
    std::fill(row + r.x, row + r.br().x, 255);
    kept_box_ |= r;
    if (run.piece == hand) hand_box_ |= r;
    kept_runs_.push_back({r.y, r.x, r.br().x, run.piece});
  }
  FillHoles(bgr, mask);
}

void StatisticalExtractor::FillHoles(const cv::Mat& bgr, cv::Mat* mask) {
  // Holes: background pieces enclosed by the mask, filled when the frame
  // inside has the colour of the hand round them (the hand over a background
  // of its own colour: a finger crossing it, a palm over a patch, sensor
  // noise) or they are tiny (a pixel's colour alone says little), left
  // otherwise (the gap of a pinch, or between touching fingers, shows the
  // background: filling small holes whatever their colour gave the tuning
  // seed worse angles). From the runs of the kept pieces: most frames' masks
  // have none, and tracing the holes' contours (cv::findContours) cost more
  // than the rest of Connect.
  if (o_.fill_holes <= 0 || kept_box_.empty()) return;
  FindHoles(kept_runs_, kept_box_, &holes_);
  for (size_t i = 0; i < holes_.count(); ++i) {
    const std::span<const PixelRun> runs = holes_.Runs(i);
    int area = 0;
    for (const PixelRun& run : runs) area += run.to - run.from;
    if (area > o_.fill_holes && !HandColouredHole(bgr, *mask, holes_.boxes[i], runs)) continue;
    for (const PixelRun& run : runs) {
      uint8_t* row = mask->ptr<uint8_t>(run.y);
      std::fill(row + run.from, row + run.to, 255);
    }
  }
}

void StatisticalExtractor::BridgeToForearm(cv::Mat* mask) {
  if (kept_box_.empty()) return;
  // The pieces as the features will see them: after the trim, which may have
  // cut a thin wrist.
  FindRunPieces((*mask)(kept_box_), &final_pieces_);
  const int hand = final_pieces_.Largest();
  if (hand < 0) return;
  std::vector<cv::Rect>& boxes = piece_boxes_;
  boxes.assign(final_pieces_.count(), cv::Rect());
  const auto frame_rect = [&](const PixelRun& run) {
    return cv::Rect(kept_box_.x + run.from, kept_box_.y + run.y, run.to - run.from, 1);
  };
  for (const PixelRun& run : final_pieces_.runs) boxes[run.piece] |= frame_rect(run);
  if (OnFrameBorder(boxes[hand])) return;
  const cv::Rect near = Grown(boxes[hand], 2 * kBridgeGap + 1) & cv::Rect({}, size_);
  cv::Mat hand_part = cv::Mat::zeros(near.size(), CV_8UC1), forearm = hand_part.clone();
  for (const PixelRun& run : final_pieces_.runs) {
    const bool is_hand = run.piece == hand;
    if (!is_hand && !OnFrameBorder(boxes[run.piece])) continue;
    const cv::Rect r = frame_rect(run) & near;
    if (!r.empty()) (is_hand ? hand_part : forearm)(r - near.tl()).setTo(255);
  }
  if (cv::countNonZero(forearm) == 0) return;
  // The closing's additions are kept only where they are within the widest
  // gap of both pieces: between the hand and its forearm, not between fingers.
  const cv::Mat close =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * kBridgeGap + 1, 2 * kBridgeGap + 1});
  const cv::Mat reach =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, {4 * kBridgeGap + 1, 4 * kBridgeGap + 1});
  cv::Mat near_hand, near_forearm;
  cv::dilate(hand_part, near_hand, reach);
  cv::dilate(forearm, near_forearm, reach);
  const cv::Mat zone = near_hand & near_forearm & ((hand_part | forearm) == 0);
  if (cv::countNonZero(zone) == 0) return;
  cv::Mat joined;
  cv::morphologyEx(hand_part | forearm, joined, cv::MORPH_CLOSE, close);
  (*mask)(near) |= joined & zone;
  // The hand now reaches the border through its forearm: its box, for tracking.
  hand_box_ = boxes[hand];
  for (const PixelRun& run : final_pieces_.runs) {
    const cv::Rect inside = frame_rect(run) & near;
    if (run.piece != hand && OnFrameBorder(boxes[run.piece]) && !inside.empty() &&
        cv::countNonZero(near_hand(inside - near.tl())) > 0) {
      hand_box_ |= boxes[run.piece];
    }
  }
}

bool StatisticalExtractor::HandColouredHole(const cv::Mat& bgr, const cv::Mat& mask,
                                            const cv::Rect& box, std::span<const PixelRun> runs) {
  const int ring = 3;  // pixels of hand round the hole compared with it
  // The hole and the pixels within `ring` of it (Chebyshev), marked in a
  // buffer over its box grown by the ring: 2 in the hole, 1 near it.
  const cv::Rect r = Grown(box, ring) & kept_box_;
  cv::Mat near = Head(near_hole_, r.size());
  near.setTo(0);
  for (const PixelRun& run : runs) {
    const int from = std::max(run.from - ring, r.x) - r.x;
    const int to = std::min(run.to + ring, r.br().x) - r.x;
    for (int y = std::max(run.y - ring, r.y); y < std::min(run.y + ring + 1, r.br().y); ++y) {
      uint8_t* n = near.ptr<uint8_t>(y - r.y);
      std::fill(n + from, n + to, uint8_t{1});
    }
  }
  for (const PixelRun& run : runs) {
    uint8_t* n = near.ptr<uint8_t>(run.y - r.y) - r.x;
    std::fill(n + run.from, n + run.to, uint8_t{2});
  }
  cv::Vec3d in, around;
  int in_count = 0, around_count = 0;
  for (int y = 0; y < r.height; ++y) {
    const uint8_t* n = near.ptr<uint8_t>(y);
    const uint8_t* m = mask.ptr<uint8_t>(r.y + y) + r.x;
    const cv::Vec3b* f = bgr.ptr<cv::Vec3b>(r.y + y) + r.x;
    for (int x = 0; x < r.width; ++x) {
      if (n[x] == 2) {
        in += cv::Vec3d(f[x]);
        ++in_count;
      } else if (n[x] == 1 && m[x] != 0) {
        around += cv::Vec3d(f[x]);
        ++around_count;
      }
    }
  }
  // A hole is enclosed by the mask, so some of it is round it; no test for none.
  return around_count > 0 && cv::norm(in / in_count - around / around_count) < kHoleColourMatch;
}

std::array<bool, 4> StatisticalExtractor::ReachedSides() const {
  // Sides of the region on the frame's border do not count: the forearm enters there.
  const cv::Rect& box = hand_box_;
  if (box.empty()) return {};
  const int left = region_.x > 0 ? region_.x + kEdgeClearance : 0;
  const int top = region_.y > 0 ? region_.y + kEdgeClearance : 0;
  const int right = region_.br().x - (region_.br().x < size_.width ? kEdgeClearance : 0);
  const int bottom = region_.br().y - (region_.br().y < size_.height ? kEdgeClearance : 0);
  return {(box.x < left), (box.y < top), (box.br().x > right), (box.br().y > bottom)};
}

cv::Rect StatisticalExtractor::Tracked() const {
  std::array<int, 4> reach;
  for (int i = 0; i < 4; ++i) {
    reach[i] = std::clamp(2 * last_moves_[i] + kMinReach, kMinReach, kMaxReach);
  }
  const cv::Point from = last_box_.tl() - cv::Point(reach[0], reach[1]);
  const cv::Point to = last_box_.br() + cv::Point(reach[2], reach[3]);
  return cv::Rect(from, to) & cv::Rect({}, size_);
}

cv::Rect StatisticalExtractor::Outgrown() const {
  const std::array<bool, 4> reached = ReachedSides();
  const cv::Rect& box = hand_box_;
  const int left = reached[0] ? box.x - kMaxReach : region_.x;
  const int top = reached[1] ? box.y - kMaxReach : region_.y;
  const int right = reached[2] ? box.br().x + kMaxReach : region_.br().x;
  const int bottom = reached[3] ? box.br().y + kMaxReach : region_.br().y;
  return cv::Rect(cv::Point(left, top), cv::Point(right, bottom)) & cv::Rect({}, size_);
}

void StatisticalExtractor::TrimRim(const cv::Mat& bgr, const cv::Vec3f& ig, cv::Mat* mask) {
  // An edge pixel mixes hand and background (anti-aliasing, blur, the sensor's
  // footprint, JPEG ringing); the weak threshold takes it in at a small share
  // of hand. Trim it where it is less than half hand, so that the outline lies
  // where a rendered silhouette's does, when two tests agree:
  //  - it is less than kRimShare as far from its background as the farthest
  //    pixel of the 7x7 window round it (noise and texture bias that maximum
  //    upwards, hence a share under a half);
  //  - its colour, as a mix of its own background and of the hand's core
  //    nearby (HandShare), is less than half the core's. Over a textured
  //    background the first test alone trims a hand pixel whose background
  //    happens to be like the hand and the second sees it is hand; with JPEG
  //    colour (chroma at half resolution) the second alone is unreliable.
  // The window, the shares and the contrast are the tuning seed's best worst
  // condition. A few passes, as ringing and blur reach a few pixels out: the
  // first over the outline, the next over the pixels beside those the last
  // pass trimmed.
  const cv::Rect& box = kept_box_;
  if (box.empty()) return;
  // The outline and the core's sums band by band of rows (TrimBands); the
  // distances' windows are cut to where distance_ is this frame's.
  const cv::Rect near = Grown(box, 2) & work_;
  TrimBands();
  candidates_.clear();
  for (size_t i = 0; i < trim_bands_.size(); ++i) {
    const cv::Rect& band = trim_bands_[i];
    if (band.empty()) continue;  // no mask pixel, so no candidate and no window read
    // The frame's edge does not make an outline: past it counts as set.
    OutlinePixels(*mask, band, &band_outline_);
    candidates_.insert(candidates_.end(), band_outline_.begin(), band_outline_.end());
    core_sums_[i].Compute(bgr, *mask, Grown(band, CoreWindowSums::kRadius) & box);
  }
  // The passes without a branch on a pixel's tests: about half the
  // candidates are trimmed, and a guess at which costs more than the tests.
  // Those on the outline and faint are gathered first, then those of them
  // whose colour is not half hand's (HandShare, the costlier test): each list
  // takes a slot for every pixel tested and keeps it when it passes.
  const float faint_factor = 1 / (kRimShare * kRimShare);
  // The mask's pixels through a pointer and step held here: a byte's store
  // may alias anything, so that the compiler would read them again after each.
  uint8_t* const mask_data = mask->data;
  const size_t mask_step = mask->step;
  const auto pixel = [&](cv::Point p) -> uint8_t& { return mask_data[p.y * mask_step + p.x]; };
  // The next pass's candidates are marked in the mask as they are queued
  // (kQueued, set for every test), so that a pixel beside two trimmed ones is
  // tested once; set again before their pass.
  const auto unmark = [&] {
    for (const cv::Point& p : candidates_) pixel(p) = 255;
  };
  for (int pass = 0; pass < kTrimPasses && !candidates_.empty(); ++pass) {
    if (pass > 0) unmark();
    faint_.resize(candidates_.size());
    nearby_.resize(candidates_.size());
    WindowMaxima7x7(distance_, near, candidates_, nearby_.data());
    // Every candidate is on the outline: the first pass's are the outline, a
    // later pass's are set and beside a pixel the pass before trimmed.
    size_t faint = 0;
    for (size_t i = 0; i < candidates_.size(); ++i) {
      // d < share^2 x the window's maximum (squared distances, so the share squared).
      const cv::Point p = candidates_[i];
      faint_[faint] = p;
      faint += nearby_[i] > distance_.at<float>(p) * faint_factor;
    }
    trimmed_.resize(faint);
    size_t trimmed = 0;
    for (size_t i = 0; i < faint; ++i) {
      // Not at least half hand, or nothing to tell (NaN).
      trimmed_[trimmed] = faint_[i];
      trimmed += !(HandShare(bgr, ig, faint_[i]) >= kMinHandShare);
    }
    trimmed_.resize(trimmed);
    for (const cv::Point& p : trimmed_) pixel(p) = 0;
    candidates_.resize(4 * trimmed_.size());
    cv::Point* const queued = candidates_.data();
    const int left = box.x, right = box.br().x - 1, top = box.y, bottom = box.br().y - 1;
    size_t next = 0;
    for (const cv::Point& p : trimmed_) {
      for (const cv::Point& q :
           {p + cv::Point(1, 0), p - cv::Point(1, 0), p + cv::Point(0, 1), p - cv::Point(0, 1)}) {
        // Read inside the box whatever q is; kept when q is in it, set and
        // not queued yet.
        const cv::Point in(std::clamp(q.x, left, right), std::clamp(q.y, top, bottom));
        uint8_t& m = pixel(in);
        const bool queue = (q == in) & (m == 255);
        m -= queue * (255 - kQueued);
        queued[next] = q;
        next += queue;
      }
    }
    candidates_.resize(next);
  }
  unmark();  // those queued for a pass after the last
}

void StatisticalExtractor::TrimBands() {
  // The outline and the core's sums band by band of rows, over the columns
  // the mask spans in each, when that is less work than the box: a forearm
  // entering from a corner leaves most of the box empty, and the sums are
  // read at the mask's pixels only. A window round a pixel of a band is
  // inside the band's area but where the box's own would cut it, so it holds
  // what the box's would.
  const cv::Rect& box = kept_box_;
  trim_bands_.clear();
  size_t run = 0;  // kept_runs_ are in raster order
  int band_area = 0;
  for (int y = box.y; y < box.br().y; y += kTrimBandRows) {
    const int band_end = std::min(y + kTrimBandRows, box.br().y);
    int from = box.br().x, to = box.x;
    for (; run < kept_runs_.size() && kept_runs_[run].y < band_end; ++run) {
      from = std::min(from, kept_runs_[run].from);
      to = std::max(to, kept_runs_[run].to);
    }
    trim_bands_.push_back(to > from ? cv::Rect(from, y, to - from, band_end - y) : cv::Rect());
    // The rows and columns past a band are work too (the sums reach 2, and
    // a band costs a call of each kernel: 3 a side timed best).
    if (to > from) band_area += (to - from + 6) * (band_end - y + 6);
  }
  band_shift_ = kTrimBandShift;
  if (band_area > kMaxBandShare * (box.width + 6) * (box.height + 6)) {
    trim_bands_.assign(1, box);
    band_shift_ = 16;  // more than a frame's rows
  }
}

float StatisticalExtractor::HandShare(const cv::Mat& bgr, const cv::Vec3f& ig, cv::Point p) const {
  // Every value computed and NaN chosen at the end, without a branch.
  // The core's pixels round p, and their colour's sums.
  const cv::Vec4i core = core_sums_[TrimBand(p.y)].Window(p);
  const int n = core[0];
  const size_t i = static_cast<size_t>(p.y) * size_.width + p.x;
  const cv::Vec3f background(mb_[i], mg_[i], mr_[i]);
  const cv::Vec3b& v = bgr.at<cv::Vec3b>(p);
  const cv::Vec3f hand =
      cv::Vec3f(core[1] * ig[0], core[2] * ig[1], core[3] * ig[2]) / std::max(n, 1) - background;
  const cv::Vec3f pixel = cv::Vec3f(v[0] * ig[0], v[1] * ig[1], v[2] * ig[2]) - background;
  const float contrast = hand.dot(hand);
  const float share = pixel.dot(hand) / contrast;
  // No core nearby, or the hand looks like its background here: no share to tell.
  const bool untold = (n == 0) | (contrast < kMinContrast * kMinContrast * noise2_[i]);
  return untold ? NAN : share;
}

void StatisticalExtractor::Adapt(const cv::Mat& bgr, const cv::Vec3f& ig) {
  if (o_.adapt_rate <= 0) return;
  // An eighth of the rows a frame, in turn: the background changes slowly,
  // and this is the extractor's costliest loop when done whole.
  phase_ = (phase_ + 1) % kAdaptRowStride;
  const cv::Rect hand = last_box_.empty() ? cv::Rect() : Grown(last_box_, 4);
  const float a = static_cast<float>(o_.adapt_rate);
  const int width = size_.width;
  for (int y = phase_; y < size_.height; y += kAdaptRowStride) {
    const bool row_has_hand = y >= hand.y && y < hand.y + hand.height;
    const int skip_from = row_has_hand ? std::clamp(hand.x, 0, width) : width;
    const int skip_to = row_has_hand ? std::clamp(hand.x + hand.width, 0, width) : width;
    const size_t row = static_cast<size_t>(y) * width;
    const uint8_t* frame = bgr.ptr<uint8_t>(y);
    if (y + kAdaptRowStride < size_.height) {  // the next row this frame updates
      Prefetch(bgr.ptr<uint8_t>(y + kAdaptRowStride), 3 * width);
    }
    float *mb = &mb_[row], *mg = &mg_[row], *mr = &mr_[row];
    BlendTowards(skip_from, frame, ig, a, mb, mg, mr);
    BlendTowards(width - skip_to, frame + 3 * skip_to, ig, a, mb + skip_to, mg + skip_to,
                 mr + skip_to);
    if (y % gain_stride_ != gain_stride_ / 2) continue;
    cv::Vec3f* grid = &gain_grid_[static_cast<size_t>(y / gain_stride_) * GainColumns()];
    for (int x = gain_stride_ / 2; x < width; x += gain_stride_) *grid++ = {mb[x], mg[x], mr[x]};
  }
}

void StatisticalExtractor::Segment(const cv::Mat& bgr, const cv::Vec3f& inverse_gain,
                                   const cv::Rect& region, cv::Mat* mask, const cv::Rect& done) {
  region_ = region;
  work_ = Grown(region, kTextureRadius) & cv::Rect({}, size_);
  Classify(bgr, inverse_gain, done);
  Connect(bgr, mask);
}

ExtractionStats StatisticalExtractor::Extract(const cv::Mat& bgr, cv::Mat* mask) {
  CheckFrame(bgr, size_);
  const cv::Vec3f gain = Gain(bgr);
  const cv::Vec3f inverse(1 / gain[0], 1 / gain[1], 1 / gain[2]);
  const cv::Rect frame({}, size_);
  const bool track =
      !last_box_.empty() && OnFrameBorder(last_box_) && ++frames_since_full_ < kFullFrameEvery;
  Segment(bgr, inverse, track ? Tracked() : frame, mask);
  if (track && !hand_box_.empty() && ReachesEdge()) {
    // The hand outgrew its region, mostly by a few pixels (fingers opening
    // faster than the last move said): the region round what was found
    // first, before the whole frame. The tests made are kept.
    const cv::Rect done = work_;  // a copy: Segment sets work_
    Segment(bgr, inverse, Outgrown(), mask, done);
  }
  if (track && (hand_box_.empty() || ReachesEdge())) {
    // The tracked region's tests are this frame's: only the rest is tested.
    const cv::Rect done = work_;
    Segment(bgr, inverse, frame, mask, done);
  }
  if (region_ == frame) frames_since_full_ = 0;
  TrimRim(bgr, inverse, mask);
  BridgeToForearm(mask);
  last_moves_ = OutwardMoves(last_box_, hand_box_, kMaxReach);
  last_box_ = hand_box_;
  Adapt(bgr, inverse);
  ExtractionStats stats;
  // Green weighs most in brightness; the gate (view_plausibility.h) reads this.
  stats.brightness_ratio = 0.11 * gain[0] + 0.59 * gain[1] + 0.3 * gain[2];
  // The mask is zero outside the region, and the kept pieces' box holds what
  // the trim left and what the bridge closed between them.
  stats.content = kept_box_;
  return stats;
}

}  // namespace

std::unique_ptr<HandExtractor> MakeStatisticalExtractor(const ExtractorOptions& options,
                                                        const BackgroundModel& background) {
  return std::make_unique<StatisticalExtractor>(options, background);
}

}  // namespace handpose
