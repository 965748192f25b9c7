// FineCells against OpenCV's area resize of the same cutout as floats (the
// reference: an area average without the rounding to bytes).
#include "handpose/features/fine_cells.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <numeric>
#include <random>

namespace handpose {
namespace {

cv::Mat RandomMask(std::mt19937& rng, cv::Size size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  std::uniform_int_distribution<int> x(0, size.width), y(0, size.height), r(2, 40);
  for (int i = 0; i < 5; ++i) {
    cv::ellipse(mask, {x(rng), y(rng)}, {r(rng), r(rng)}, x(rng), 0, 360, 255, cv::FILLED);
  }
  return mask;
}

TEST(FineCells, AreTheAreaAverageOfTheCutout) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const int grid = trial % 2 ? 32 : 24;
    const cv::Size size(std::uniform_int_distribution<int>(grid, 180)(rng),
                        std::uniform_int_distribution<int>(grid, 200)(rng));
    const cv::Mat mask = RandomMask(rng, size + cv::Size(10, 6));
    const cv::Rect cutout({4, 3}, size);
    std::vector<float> cells;
    FineCells(mask, cutout, grid, &cells);
    ASSERT_EQ(cells.size(), static_cast<size_t>(grid * grid));
    cv::Mat fractions, expected;
    mask(cutout).convertTo(fractions, CV_32F, 1.0 / 255);
    cv::resize(fractions, expected, {grid, grid}, 0, 0, cv::INTER_AREA);
    double worst = 0;
    for (int i = 0; i < grid * grid; ++i)
      worst = std::max(worst, std::abs(double{cells[i]} - expected.at<float>(i / grid, i % grid)));
    EXPECT_LT(worst, 1e-4) << "trial " << trial << ", cutout " << size;
  }
}

TEST(FineCells, OfACutoutSmallerThanTheGridKeepItsArea) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const cv::Size size(std::uniform_int_distribution<int>(8, 31)(rng),
                        std::uniform_int_distribution<int>(8, 31)(rng));
    const cv::Mat mask = RandomMask(rng, size);
    std::vector<float> cells;
    FineCells(mask, cv::Rect({}, size), 32, &cells);
    const double area = std::accumulate(cells.begin(), cells.end(), 0.0) * size.area() / (32 * 32);
    EXPECT_NEAR(area, cv::countNonZero(mask), 1e-3 * size.area()) << "trial " << trial;
  }
  std::vector<float> cells;
  FineCells(cv::Mat(10, 12, CV_8UC1, cv::Scalar(255)), cv::Rect(0, 0, 12, 10), 32, &cells);
  for (float v : cells) EXPECT_FLOAT_EQ(v, 1.0f);
}

}  // namespace
}  // namespace handpose
