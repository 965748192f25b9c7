// handdb features MASK.png [--json] [--picture P.png]: the features of one mask.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/features/feature_extractor.h"

namespace handpose::cli {
namespace {

struct FeaturesArgs {
  std::string mask_path;
  bool json = false;
  std::string picture;
};

nlohmann::ordered_json ToJson(const HandFeatures& f, const std::string& path, cv::Size size) {
  nlohmann::ordered_json j;
  const auto point = [](cv::Point2d p) { return nlohmann::json::array({p.x, p.y}); };
  j["mask"] = path;
  j["width"] = size.width;
  j["height"] = size.height;
  j["status"] = FeatureStatusName(f.status);
  j["component_area"] = f.component_area;
  j["hand_area"] = f.hand_area;
  j["forearm_found"] = f.forearm_found;
  j["inclination_deg"] = f.inclination_deg;
  j["S"] = point(f.s);
  j["S_end"] = point(f.s_end);
  j["E"] = point(f.e);
  j["E_end"] = point(f.e_end);
  j["reference_point"] = point(f.reference_point);
  j["reference_radius"] = f.reference_radius;
  j["cutout_width"] = f.cutout_size.width;
  j["cutout_height"] = f.cutout_size.height;
  j["proportions"] = {{"tall", f.proportions[0]},
                      {"topheavy", f.proportions[1]},
                      {"rightbiased", f.proportions[2]}};
  j["cells"] = f.cells;
  return j;
}

void PrintText(const HandFeatures& f, const std::string& path, cv::Size size) {
  std::printf("mask            %s (%dx%d)\n", path.c_str(), size.width, size.height);
  std::printf("status          %s\n", FeatureStatusName(f.status));
  std::printf("component area  %d px (hand and forearm)\n", f.component_area);
  if (f.forearm_found) {
    std::printf("forearm         inclination %.1f deg; S (%d,%d) S' (%d,%d) E (%d,%d) E' (%d,%d)\n",
                f.inclination_deg, f.s.x, f.s.y, f.s_end.x, f.s_end.y, f.e.x, f.e.y, f.e_end.x,
                f.e_end.y);
  } else if (f.component_area > 0) {
    std::printf("forearm         not found (the region does not touch the image border)\n");
  }
  if (!f.ok()) return;
  std::printf("reference point (%.1f, %.1f), N = %.2f px\n", f.reference_point.x,
              f.reference_point.y, f.reference_radius);
  std::printf("cutout          %d x %d px, %d hand pixels\n", f.cutout_size.width,
              f.cutout_size.height, f.hand_area);
  std::printf("proportions     tall %.4f  topheavy %.4f  rightbiased %.4f\n", f.proportions[0],
              f.proportions[1], f.proportions[2]);
  std::printf("cells           foreground %% per cell, top row first\n");
  for (int i = 0; i < kCellGrid; ++i) {
    std::printf("               ");
    for (int j = 0; j < kCellGrid; ++j) std::printf(" %3.0f", 100 * f.cells[i * kCellGrid + j]);
    std::printf("\n");
  }
}

// Left: the mask with S, S', E, E' and the reference point; right: the upright
// hand with its cutout and grid.
void WritePicture(const cv::Mat& mask, const HandFeatures& f, const cv::Mat& upright,
                  const cv::Rect& cutout, const std::string& out) {
  cv::Mat left;
  cv::cvtColor(mask, left, cv::COLOR_GRAY2BGR);
  left *= 0.6;
  if (f.forearm_found) {
    cv::line(left, f.s, f.s_end, {0, 200, 255}, 1);
    cv::line(left, f.e, f.e_end, {0, 200, 255}, 1);
    for (cv::Point p : {f.s, f.s_end, f.e, f.e_end}) cv::circle(left, p, 3, {0, 128, 255}, -1);
  }
  if (f.ok()) {
    cv::circle(left, f.reference_point, static_cast<int>(f.reference_radius), {255, 128, 0}, 1);
    cv::circle(left, f.reference_point, 2, {255, 128, 0}, -1);
  }
  cv::Mat right = cv::Mat::zeros(left.size(), CV_8UC3);
  if (f.ok()) {
    cv::Mat up;
    cv::cvtColor(upright, up, cv::COLOR_GRAY2BGR);
    up *= 0.6;
    for (int i = 0; i <= kCellGrid; ++i) {
      const int y = cutout.y + (i * cutout.height) / kCellGrid;
      const int x = cutout.x + (i * cutout.width) / kCellGrid;
      cv::line(up, {cutout.x, y}, {cutout.x + cutout.width, y}, {80, 200, 80}, 1);
      cv::line(up, {x, cutout.y}, {x, cutout.y + cutout.height}, {80, 200, 80}, 1);
    }
    const double scale = std::min(static_cast<double>(right.cols) / up.cols,
                                  static_cast<double>(right.rows) / up.rows);
    cv::Mat fitted;
    cv::resize(up, fitted, {}, std::min(scale, 3.0), std::min(scale, 3.0), cv::INTER_NEAREST);
    fitted.copyTo(right(
        cv::Rect(0, 0, std::min(fitted.cols, right.cols), std::min(fitted.rows, right.rows))));
  }
  cv::Mat both;
  cv::hconcat(left, right, both);
  WriteImage(out, both);
}

}  // namespace

Action AddFeaturesCommand(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "features", "print the silhouette features of a binary hand mask (PNG, non-zero = hand)");
  cmd->add_option("mask", args->mask_path, "mask image")->required();
  cmd->add_flag("--json", args->json, "print JSON instead of text");
  cmd->add_option("--picture", args->picture,
                  "write a PNG showing S, S', E, E', the reference point and the cutout grid");
  return [args]() {
    const cv::Mat image = ReadImage(args->mask_path, cv::IMREAD_GRAYSCALE);
    // Antialiased or JPEG masks: half-way is the edge.
    cv::Mat mask;
    cv::threshold(image, mask, 127, 255, cv::THRESH_BINARY);
    const FeatureExtractor extractor;
    cv::Mat upright;
    cv::Rect cutout;
    const HandFeatures f = extractor.Extract(mask, &upright, &cutout);
    if (args->json) {
      std::printf("%s\n", ToJson(f, args->mask_path, mask.size()).dump(2).c_str());
    } else {
      PrintText(f, args->mask_path, mask.size());
    }
    if (!args->picture.empty()) WritePicture(mask, f, upright, cutout, args->picture);
    return f.ok() ? 0 : 1;
  };
}

}  // namespace handpose::cli
