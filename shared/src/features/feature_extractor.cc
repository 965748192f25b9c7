#include "handpose/features/feature_extractor.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/features/hand_region.h"
#include "handpose/features/mask_warp.h"
#include "handpose/features/reference_point.h"
#include "handpose/features/run_pieces.h"

namespace handpose {

const char* FeatureStatusName(FeatureStatus s) {
  switch (s) {
    case FeatureStatus::kOk:
      return "ok";
    case FeatureStatus::kNoHand:
      return "no_hand";
    case FeatureStatus::kTooSmall:
      return "too_small";
  }
  return "unknown";
}

std::array<uint8_t, kNumCells> HandFeatures::QuantizedCells() const {
  std::array<uint8_t, kNumCells> q{};
  for (int i = 0; i < kNumCells; ++i) {
    q[i] = static_cast<uint8_t>(std::lround(std::clamp(cells[i], 0.0f, 1.0f) * 255.0f));
  }
  return q;
}

void FeatureOptions::Check() const {
  forearm.Check();
  if (!(min_correction_deg >= 0) || min_component_area < 1 || min_cutout_size < kCellGrid) {
    throw InputError("feature options",
                     "need a correction >= 0, an area >= 1 and a cutout of at "
                     "least the cell grid");
  }
}

std::string FeatureOptions::ToJson() const {
  nlohmann::ordered_json j;
  j["slope_step"] = forearm.slope_step;
  j["slope_window"] = forearm.slope_window;
  j["slope_std_threshold_deg"] = forearm.slope_std_threshold_deg;
  j["min_edge_points"] = forearm.min_edge_points;
  j["min_correction_deg"] = min_correction_deg;
  j["min_component_area"] = min_component_area;
  j["min_cutout_size"] = min_cutout_size;
  j["connectivity"] = 8;
  j["distance"] = "L2, 5x5 mask";
  j["cell_grid"] = kCellGrid;
  j["cell_quantization"] = "round(255 * foreground fraction)";
  return j.dump();
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& options) : options_(options) {
  options_.Check();
}

HandFeatures FeatureExtractor::Extract(const cv::Mat& mask) const {
  return Extract(mask, nullptr, nullptr);
}

HandFeatures FeatureExtractor::Extract(const cv::Mat& mask, cv::Mat* upright_out,
                                       cv::Rect* cutout_out, const cv::Rect& content,
                                       HandFrame* frame, bool cells) const {
  return ExtractFrom(mask, nullptr, upright_out, cutout_out, content, frame, cells);
}

HandFeatures FeatureExtractor::ExtractInFrame(const cv::Mat& mask, const HandFrame& frame,
                                              cv::Mat* upright_out, cv::Rect* cutout_out,
                                              const cv::Rect& content, bool cells) const {
  return ExtractFrom(mask, &frame, upright_out, cutout_out, content, nullptr, cells);
}

HandFeatures FeatureExtractor::ExtractFrom(const cv::Mat& mask, const HandFrame* given,
                                           cv::Mat* upright_out, cv::Rect* cutout_out,
                                           const cv::Rect& content, HandFrame* found,
                                           bool cells) const {
  HandFeatures f;
  f.image_size = mask.size();
  const HandRegion region = LargestComponent(mask, content);
  if (region.empty()) return f;
  f.component_area = region.area;
  f.component_box = region.box;
  f.border_sides = BorderSides(region.box, mask.size());
  f.status = FeatureStatus::kTooSmall;
  if (region.area < options_.min_component_area) return f;

  // Forearm: inclination, then cut it off at the wrist line.
  const ForearmInclination forearm =
      given != nullptr ? given->forearm : EstimateForearmInclination(region, options_.forearm);
  f.forearm_found = forearm.found;
  f.inclination_deg = forearm.angle_deg;
  f.s = forearm.s;
  f.s_end = forearm.s_end;
  f.e = forearm.e;
  f.e_end = forearm.e_end;
  // A wrist line that leaves (almost) nothing is wrong: the whole region then.
  // Otherwise the hand alone, cropped: the distance transform then works on
  // half the pixels.
  HandRegion hand = CutAtWrist(forearm, region);
  if (hand.area < options_.min_component_area) hand = region;

  const ReferencePoint ref = given != nullptr
                                 ? ReferencePoint{given->reference - hand.offset, given->radius}
                                 : FindReferencePoint(hand.mask);
  f.reference_point = cv::Point2d(ref.point + hand.offset);
  f.reference_radius = ref.radius;
  if (found != nullptr) *found = {forearm, ref.point + hand.offset, ref.radius};
  const bool rotate = forearm.found && std::abs(forearm.angle_deg) >= options_.min_correction_deg;
  UprightFeatures(hand.mask, rotate, forearm.angle_deg, ref.point, ref.radius, cells, &f,
                  upright_out, cutout_out);
  return f;
}

void FeatureExtractor::UprightFeatures(const cv::Mat& hand, bool rotate, double angle_deg,
                                       cv::Point reference, double radius, bool cells,
                                       HandFeatures* out, cv::Mat* upright_out,
                                       cv::Rect* cutout_out) const {
  HandFeatures& f = *out;
  // The upright hand: rotate about the reference point so the forearm points down.
  cv::Mat upright;
  cv::Point2d r(reference);
  if (rotate) {
    cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(reference), angle_deg, 1.0);
    const double w = hand.cols, h = hand.rows;
    double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
    for (const cv::Point2d c :
         {cv::Point2d(0, 0), cv::Point2d(w, 0), cv::Point2d(0, h), cv::Point2d(w, h)}) {
      const double x = m.at<double>(0, 0) * c.x + m.at<double>(0, 1) * c.y + m.at<double>(0, 2);
      const double y = m.at<double>(1, 0) * c.x + m.at<double>(1, 1) * c.y + m.at<double>(1, 2);
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
    m.at<double>(0, 2) -= std::floor(min_x) - 1;
    m.at<double>(1, 2) -= std::floor(min_y) - 1;
    const cv::Size size(static_cast<int>(std::ceil(max_x) - std::floor(min_x)) + 2,
                        static_cast<int>(std::ceil(max_y) - std::floor(min_y)) + 2);
    WarpMaskNearest(hand, m, size, &upright);
    r = {m.at<double>(0, 0) * reference.x + m.at<double>(0, 1) * reference.y + m.at<double>(0, 2),
         m.at<double>(1, 0) * reference.x + m.at<double>(1, 1) * reference.y + m.at<double>(1, 2)};
  } else {
    upright = hand;
  }

  // The cutout: top, left and right ends of the hand; bottom N below the reference point.
  const cv::Rect full = SetPixelsBox(upright);
  if (full.empty()) return;
  const int top = full.y;
  const int bottom = std::min(full.y + full.height - 1, static_cast<int>(std::floor(r.y + radius)));
  if (bottom < top) return;
  const cv::Rect band = SetPixelsBox(upright.rowRange(top, bottom + 1));
  const cv::Rect cutout(band.x, top, band.width, bottom - top + 1);
  f.cutout_size = cutout.size();
  if (cutout.width < options_.min_cutout_size || cutout.height < options_.min_cutout_size) {
    return;
  }
  const double H = cutout.height, W = cutout.width;
  f.proportions[0] = static_cast<float>(H / (H + W));
  f.proportions[1] = static_cast<float>(std::clamp((r.y - cutout.y) / H, 0.0, 1.0));
  f.proportions[2] = static_cast<float>(std::clamp((cutout.x + W - 1 - r.x) / W, 0.0, 1.0));

  f.status = FeatureStatus::kOk;
  if (upright_out != nullptr) *upright_out = upright;
  if (cutout_out != nullptr) *cutout_out = cutout;
  if (cells) CountCells(upright, cutout, &f);
}

void FeatureExtractor::CountCells(const cv::Mat& upright, const cv::Rect& cutout,
                                  HandFeatures* out) {
  HandFeatures& f = *out;
  // Cells: row i spans [top + floor(i H / 8), top + floor((i + 1) H / 8)), and alike
  // for columns, so every pixel of the cutout is in exactly one cell.
  // Counted a row at a time: 64 calls of cv::countNonZero on views cost more
  // than the few thousand pixels they count.
  f.hand_area = 0;
  std::array<int, kCellGrid + 1> column_edges;
  for (int j = 0; j <= kCellGrid; ++j) column_edges[j] = cutout.x + (j * cutout.width) / kCellGrid;
  for (int i = 0; i < kCellGrid; ++i) {
    const int y0 = cutout.y + (i * cutout.height) / kCellGrid;
    const int y1 = cutout.y + ((i + 1) * cutout.height) / kCellGrid;
    std::array<int, kCellGrid> counts{};
    for (int y = y0; y < y1; ++y) {
      const uint8_t* row = upright.ptr<uint8_t>(y);
      for (int j = 0; j < kCellGrid; ++j) {
        int n = 0;
        for (int x = column_edges[j]; x < column_edges[j + 1]; ++x) n += row[x] != 0;
        counts[j] += n;
      }
    }
    for (int j = 0; j < kCellGrid; ++j) {
      const int area = (column_edges[j + 1] - column_edges[j]) * (y1 - y0);
      f.cells[i * kCellGrid + j] = static_cast<float>(counts[j]) / static_cast<float>(area);
      f.hand_area += counts[j];
    }
  }
}

}  // namespace handpose
