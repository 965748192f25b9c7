// Reading and writing images with errors that name the file, and bringing any
// image a user gives (grey, BGR, BGRA; 8 or 16 bits) to the 8-bit BGR the
// extraction works on.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace handpose {

// cv::imread that throws InputError ("cannot open" / "not a readable image").
cv::Mat ReadImage(const std::string& path, int flags);
// cv::imwrite that throws InputError when the image cannot be written.
void WriteImage(const std::string& path, const cv::Mat& image);

// `image` as CV_8UC3 BGR: grey is repeated, alpha dropped, 16 bits scaled by
// 1/257 and floats (taken as 0..1) by 255. Throws InputError naming `source`
// for anything else (2 channels, more than 4, signed or 64-bit types).
cv::Mat ToBgr8(const cv::Mat& image, const std::string& source);
// A BGR image (ToBgr8) read from a file.
cv::Mat ReadBgrImage(const std::string& path);

// Scales `image` down (area averaging, aspect kept) so that it fits within
// `limit`; smaller images are left as they are. Returns the scale applied.
double FitWithin(cv::Size limit, cv::Mat* image);

// "640x480" (or a board's "9x6") as width x height; nothing when the text is
// not two integers joined by an x. The values are not checked.
std::optional<cv::Size> ParseWxH(const std::string& text);

}  // namespace handpose
