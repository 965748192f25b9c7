// Reading and writing images with errors that name the file.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace handpose {

// cv::imread that throws InputError ("cannot open" / "not a readable image").
cv::Mat ReadImage(const std::string& path, int flags);
// cv::imwrite that throws InputError when the image cannot be written.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace handpose
