// Hand extraction from a camera frame: which pixels are the operator's hand and
// forearm. One interface, two implementations (as FAISS has one Index and many):
//  - kStatistical (the default): a per-pixel statistical background model and
//    colour distortion with shadows told apart, built for cluttered, changing
//    scenes (statistical_extractor.cc, docs/matcher.md);
//  - kHsv: the paper's section 3.1, an HSV difference against the mean
//    background and an opening (hsv_extractor.cc), kept as the reference.
// The largest connected component is taken by the shared FeatureExtractor, as
// for rendered silhouettes.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>

namespace handpose {

enum class ExtractionMethod { kStatistical, kHsv };

struct ExtractorOptions {
  ExtractionMethod method = ExtractionMethod::kStatistical;

  // kStatistical. Against the background's per-pixel mean and noise, after the
  // frame's global gain and white balance are matched to the background's:
  double strong_sigmas = 4.0;   // colour distortion above this many noise sd: hand
  double weak_sigmas = 2.8;     // above this: hand when connected to a strong pixel
  double noise_floor = 4.0;     // the least noise sd assumed per pixel (compression, aliasing)
  double shadow_darkest = 0.5;  // a shadow darkens the background at most to this
  double brighter = 1.3;        // brighter than the background by this: hand
  double dark_background = 40;  // background darker than this: a plain difference
  double texture_min_sd = 6;    // background brightness sd over 5x5 that counts as texture
  double texture_max_correlation = 0.7;  // below this the texture is hidden: weak hand
  // The background follows slow change away from the hand: a row takes this
  // share of the frame each time it is updated (every 8th frame).
  double adapt_rate = 0.04;
  // Holes in the mask up to this many pixels are filled, larger ones when the
  // frame inside has the colour of the hand round them (0: none filled).
  int fill_holes = 1;
  int min_area = 40;  // smaller pieces are dropped

  // kHsv: a pixel is hand when it differs from the background in any of these ways.
  int hue_threshold = 12;         // hue difference (OpenCV hue, 0..179, circular) ...
  int hue_min_saturation = 50;    // ... counted only where both are this saturated
  int saturation_threshold = 60;  // saturation difference, 0..255
  int value_threshold = 80;       // brightness difference, 0..255: large, so that a
                                  // lighting change alone is not taken for a hand
  int opening_size = 3;           // square kernel of the opening, pixels (0: none)
  void Check() const;             // throws InputError
};

// The background: per-pixel statistics of hand-free frames.
class BackgroundModel {
 public:
  // A hand-free frame; InputError when it is not CV_8UC3 or not of the size of the first.
  void Add(const cv::Mat& bgr);
  bool empty() const { return count_ == 0; }
  int frames() const { return count_; }
  cv::Size size() const { return sum_.size(); }
  cv::Mat Mean() const;    // CV_32FC3, BGR
  cv::Mat Spread() const;  // CV_32FC1: the noise sd per pixel over the channels (0 for one frame)
  // The mean in HSV, as three planes (computed when asked).
  const std::array<cv::Mat, 3>& hsv_planes() const;

 private:
  cv::Mat sum_, sum2_;  // CV_32FC3
  int count_ = 0;
  mutable std::array<cv::Mat, 3> planes_;
  mutable int planes_count_ = -1;
};

// What extraction saw besides the mask.
struct ExtractionStats {
  // The frame's brightness over the background's, away from the mask: about 1
  // while the lighting is as when the background was taken.
  double brightness_ratio = 1;
  // A box that holds every set pixel of the mask (empty: anywhere), so that
  // what reads the mask next need not scan the rest of the frame.
  cv::Rect content;
};

class HandExtractor {
 public:
  virtual ~HandExtractor() = default;
  // The method the options name, for frames of the background's size.
  static std::unique_ptr<HandExtractor> Create(const ExtractorOptions& options,
                                               const BackgroundModel& background);
  // The foreground mask (CV_8UC1, 255 = hand) of a frame. `mask` is reused
  // between calls. A frame of another size or type than the background's is an
  // InputError. Frames come in order: an extractor may learn from them.
  virtual ExtractionStats Extract(const cv::Mat& bgr, cv::Mat* mask) = 0;

 protected:
  // InputError unless the frame is 8-bit BGR of the background's size.
  static void CheckFrame(const cv::Mat& bgr, cv::Size background);
};

// The paper's extractor (section 3.1).
std::unique_ptr<HandExtractor> MakeHsvExtractor(const ExtractorOptions& options,
                                                const BackgroundModel& background);
// The statistical extractor.
std::unique_ptr<HandExtractor> MakeStatisticalExtractor(const ExtractorOptions& options,
                                                        const BackgroundModel& background);

}  // namespace handpose
