// What a real camera adds to a rendered hand (internal to the builder's test
// material): backgrounds (smooth, cluttered with skin-like hues and texture, a
// photograph), the hand's shadow on them, lighting changes and drift, sensor
// noise, JPEG compression. Every function is deterministic from its seed.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handpose::internal {

// The rendered skin colours (linear RGB reflectance) for light, medium and dark
// skin, indexed by SkinTone.
cv::Vec3f SkinRgb(int tone);

// A smooth background: a colour gradient with soft blobs, different per camera.
cv::Mat SmoothBackground(cv::Size size, uint64_t seed, int cam);
// A few flat shapes and lines on it (the "noisy" condition's clutter).
void AddShapes(cv::Mat* bg, uint64_t seed, int cam);
// A cluttered room: many overlapping textured shapes (stripes, checks, noise),
// half of them in skin-like hues, covering the middle of the image where the
// hand will be as well as the rest.
cv::Mat ClutterBackground(cv::Size size, uint64_t seed, int cam);
// The images (.jpg, .png, .webp) of a folder, sorted by name; InputError when none.
std::vector<std::string> PhotoFiles(const std::string& dir);
// A random crop (a third to all of the shorter side) of a photo, scaled to `size`.
cv::Mat PhotoBackground(const cv::Mat& photo, cv::Size size, uint64_t seed, int cam);

// The hand's shadow on the background: the mask shifted away from the light,
// blurred, darkening what is behind it to `darkness` (0.6: 40% darker).
void CastShadow(const cv::Mat& mask, cv::Point offset, double darkness, cv::Mat* frame);
// The whole frame times a gain and per-channel white balance (B, G, R).
void ApplyLighting(double gain, const cv::Vec3d& white_balance, cv::Mat* frame);
// Shot and read noise: sd = sqrt(read^2 + shot * intensity), in grey levels.
void AddSensorNoise(double read_sd, double shot, cv::RNG* rng, cv::Mat* frame);
// Through JPEG and back, as a webcam's MJPEG stream delivers it.
void JpegRoundTrip(int quality, cv::Mat* frame);

}  // namespace handpose::internal
