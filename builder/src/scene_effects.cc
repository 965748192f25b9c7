#include "scene_effects.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "handpose/core/error.h"

namespace handpose::internal {

cv::Mat SmoothBackground(cv::Size size, uint64_t seed, int cam) {
  cv::RNG rng(seed * 7919 + cam);
  cv::Mat bg(size, CV_8UC3);
  const cv::Vec3f a(rng.uniform(40, 120), rng.uniform(60, 140), rng.uniform(40, 100));
  const cv::Vec3f b(rng.uniform(80, 200), rng.uniform(60, 160), rng.uniform(40, 120));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float t =
          0.5f * (static_cast<float>(x) / size.width + static_cast<float>(y) / size.height);
      const cv::Vec3f c = a * (1 - t) + b * t;
      bg.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]),
                    cv::saturate_cast<uint8_t>(c[2]));
    }
  }
  for (int i = 0; i < 6; ++i) {
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar colour(rng.uniform(30, 200), rng.uniform(30, 200), rng.uniform(30, 120));
    cv::circle(bg, centre, rng.uniform(10, 40), colour, cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(bg, bg, {5, 5}, 0);
  return bg;
}

void AddShapes(cv::Mat* bg, uint64_t seed, int cam) {
  cv::RNG rng(seed * 15485863 + cam);
  for (int i = 0; i < 14; ++i) {
    const cv::Scalar colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    const cv::Point a(rng.uniform(0, bg->cols), rng.uniform(0, bg->rows));
    if (i % 2 == 0) {
      cv::rectangle(*bg, a, a + cv::Point(rng.uniform(8, 60), rng.uniform(8, 60)), colour,
                    cv::FILLED);
    } else {
      cv::line(*bg, a, cv::Point(rng.uniform(0, bg->cols), rng.uniform(0, bg->rows)), colour,
               rng.uniform(1, 5), cv::LINE_AA);
    }
  }
}

namespace {

// A skin-like colour (BGR) of some tone and lighting.
cv::Scalar SkinLike(cv::RNG& rng) {
  const double v = rng.uniform(90.0, 235.0);
  return {v * rng.uniform(0.45, 0.7), v * rng.uniform(0.6, 0.85), v};
}

// A texture to fill a shape with: stripes, a check or grain around `colour`.
cv::Mat Texture(cv::Size size, const cv::Scalar& colour, cv::RNG& rng) {
  cv::Mat t(size, CV_8UC3, colour);
  const int kind = rng.uniform(0, 3);
  const int period = rng.uniform(3, 14);
  const double contrast = rng.uniform(0.15, 0.5);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool dark = kind == 0   ? (x / period) % 2 == 0
                        : kind == 1 ? ((x / period) + (y / period)) % 2 == 0
                                    : rng.uniform(0.0, 1.0) < 0.5;
      if (dark) t.at<cv::Vec3b>(y, x) *= 1.0 - contrast;
    }
  }
  return t;
}

}  // namespace

cv::Mat ClutterBackground(cv::Size size, uint64_t seed, int cam) {
  cv::RNG rng(seed * 2654435761u + cam * 97 + 5);
  cv::Mat bg = SmoothBackground(size, seed + 11, cam);
  for (int i = 0; i < 26; ++i) {
    const bool skin = i % 2 == 0;
    const cv::Scalar colour =
        skin ? SkinLike(rng)
             : cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    // Every third shape sits in the middle, where the hand will be.
    const bool middle = i % 3 == 0;
    const cv::Point c(
        middle ? rng.uniform(size.width / 3, 2 * size.width / 3) : rng.uniform(0, size.width),
        middle ? rng.uniform(size.height / 4, 3 * size.height / 4) : rng.uniform(0, size.height));
    const cv::Size axes(rng.uniform(8, size.width / 5), rng.uniform(8, size.height / 4));
    cv::Mat shape = cv::Mat::zeros(size, CV_8UC1);
    if (i % 4 == 1) {
      cv::rectangle(shape, c - cv::Point(axes), c + cv::Point(axes), 255, cv::FILLED);
    } else {
      cv::ellipse(shape, c, axes, rng.uniform(0, 180), 0, 360, 255, cv::FILLED);
    }
    Texture(size, colour, rng).copyTo(bg, shape);
  }
  return bg;
}

std::vector<std::string> PhotoFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".webp") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw InputError(dir,
                     "no photographs (.jpg, .png, .webp) for the photo background "
                     "(Debian's gnome-backgrounds puts some in /usr/share/backgrounds/gnome)");
  }
  return files;
}

cv::Mat PhotoBackground(const cv::Mat& photo, cv::Size size, uint64_t seed, int cam) {
  cv::RNG rng(seed * 40503 + cam * 13 + 1);
  const double aspect = static_cast<double>(size.width) / size.height;
  const int shorter = std::min(photo.cols, static_cast<int>(photo.rows * aspect));
  const int w = std::max(size.width, static_cast<int>(shorter * rng.uniform(0.33, 1.0)));
  const int h = std::min(photo.rows, static_cast<int>(w / aspect));
  const cv::Rect crop(rng.uniform(0, std::max(1, photo.cols - w + 1)),
                      rng.uniform(0, std::max(1, photo.rows - h + 1)), std::min(w, photo.cols), h);
  cv::Mat out;
  cv::resize(photo(crop), out, size, 0, 0, cv::INTER_AREA);
  return out;
}

void CastShadow(const cv::Mat& mask, cv::Point offset, double darkness, cv::Mat* frame) {
  cv::Mat shifted = cv::Mat::zeros(mask.size(), CV_8UC1);
  const cv::Rect from(std::max(0, -offset.x), std::max(0, -offset.y),
                      mask.cols - std::abs(offset.x), mask.rows - std::abs(offset.y));
  mask(from).copyTo(shifted(from + offset));
  cv::Mat soft;
  shifted.convertTo(soft, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(soft, soft, {0, 0}, 4.0);
  cv::Mat factor = 1.0 - (1.0 - darkness) * soft;
  cv::Mat f3;
  cv::merge(std::vector<cv::Mat>{factor, factor, factor}, f3);
  cv::Mat wide;
  frame->convertTo(wide, CV_32FC3);
  cv::multiply(wide, f3, wide);
  wide.convertTo(*frame, CV_8UC3);
}

cv::Vec3f SkinRgb(int tone) {
  static const cv::Vec3f kTones[3] = {
      {0.86f, 0.66f, 0.54f}, {0.68f, 0.48f, 0.34f}, {0.40f, 0.27f, 0.19f}};
  return kTones[std::clamp(tone, 0, 2)];
}

void ApplyLighting(double gain, const cv::Vec3d& wb, cv::Mat* frame) {
  if (gain == 1.0 && wb == cv::Vec3d(1, 1, 1)) return;
  cv::transform(*frame, *frame,
                cv::Matx33d(gain * wb[0], 0, 0, 0, gain * wb[1], 0, 0, 0, gain * wb[2]));
}

void AddSensorNoise(double read_sd, double shot, cv::RNG* rng, cv::Mat* frame) {
  if (read_sd <= 0 && shot <= 0) return;
  cv::Mat wide;
  frame->convertTo(wide, CV_32FC3);
  cv::Mat noise(frame->size(), CV_32FC3);
  rng->fill(noise, cv::RNG::NORMAL, 0, 1);
  cv::Mat sd;
  cv::sqrt(wide * shot + read_sd * read_sd, sd);
  cv::multiply(noise, sd, noise);
  wide += noise;
  wide.convertTo(*frame, CV_8UC3);
}

void JpegRoundTrip(int quality, cv::Mat* frame) {
  if (quality <= 0) return;
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", *frame, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  *frame = cv::imdecode(bytes, cv::IMREAD_COLOR);
}

}  // namespace handpose::internal
