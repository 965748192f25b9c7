// The run labelling against OpenCV's pixel labelling as the oracle.
#include "handpose/features/run_pieces.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <array>
#include <map>
#include <random>

namespace handpose {
namespace {

// Random blobs and specks of `density`, so that pieces meet at corners and
// runs of every length occur (the 8-byte steps and their tails).
cv::Mat RandomMask(std::mt19937* rng, cv::Size size, double density) {
  cv::Mat mask(size, CV_8UC1);
  std::bernoulli_distribution set(density);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) mask.at<uint8_t>(y, x) = set(*rng) ? 255 : 0;
  }
  cv::Mat blobs;
  cv::morphologyEx(mask, blobs, cv::MORPH_CLOSE, cv::Mat());
  return (std::uniform_int_distribution<int>(0, 1)(*rng) ? blobs : mask);
}

// The piece of every pixel (-1: not set), from the runs.
cv::Mat PieceImage(const RunPieces& pieces, cv::Size size) {
  cv::Mat image(size, CV_32SC1, cv::Scalar(-1));
  for (const PixelRun& r : pieces.runs) {
    for (int x = r.from; x < r.to; ++x) image.at<int>(r.y, x) = r.piece;
  }
  return image;
}

TEST(RunPieces, SamePiecesAsPixelLabelling) {
  std::mt19937 rng(7);
  RunPieces pieces;  // reused across images, as the callers do
  for (int trial = 0; trial < 60; ++trial) {
    // Wide and sparse ones too; widths at and round the 64-pixel steps of
    // a row first.
    const std::array<int, 5> steps{63, 64, 65, 128, 129};
    const int width = trial < 5 ? steps[trial] : 1 + static_cast<int>(rng() % 200);
    const cv::Size size(width, 1 + static_cast<int>(rng() % 40));
    const double density = trial % 5 == 0 ? 0.005 : 0.1 + 0.8 * (trial % 10) / 9.0;
    const cv::Mat mask = RandomMask(&rng, size, density);
    cv::Mat labels;
    const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
    FindRunPieces(mask, &pieces);
    ASSERT_EQ(pieces.count(), n - 1) << "trial " << trial;
    const cv::Mat piece = PieceImage(pieces, size);
    std::map<int, int> label_of_piece;
    int next = 0;  // raster order of first pixels numbers the pieces 0, 1, ...
    std::vector<int> area(n - 1, 0);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const int p = piece.at<int>(y, x), l = labels.at<int>(y, x);
        ASSERT_EQ(p < 0, l == 0) << "trial " << trial << " at " << x << "," << y;
        if (p < 0) continue;
        ++area[p];
        const auto [it, is_new] = label_of_piece.emplace(p, l);
        ASSERT_EQ(it->second, l) << "a piece spans two components, trial " << trial;
        if (is_new) {
          EXPECT_EQ(p, next++);
        }
      }
    }
    EXPECT_EQ(area, pieces.area);
  }
}

TEST(RunPieces, CornerTouchJoinsAndLargestTiesGoFirst) {
  cv::Mat mask = cv::Mat::zeros(4, 12, CV_8UC1);
  mask.at<uint8_t>(0, 0) = mask.at<uint8_t>(1, 1) = 255;    // a diagonal pair: one piece
  mask.at<uint8_t>(3, 10) = mask.at<uint8_t>(3, 11) = 255;  // as large, later
  mask.at<uint8_t>(0, 5) = 255;                             // smaller
  RunPieces pieces;
  FindRunPieces(mask, &pieces);
  ASSERT_EQ(pieces.count(), 3);
  EXPECT_EQ(pieces.area, (std::vector<int>{2, 1, 2}));
  EXPECT_EQ(pieces.Largest(), 0);
  FindRunPieces(cv::Mat::zeros(3, 3, CV_8UC1), &pieces);
  EXPECT_EQ(pieces.Largest(), -1);
}

TEST(SetPixelsBox, IsOpenCvsBoundingRect) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 80; ++trial) {
    const cv::Size size(1 + static_cast<int>(rng() % 200), 1 + static_cast<int>(rng() % 40));
    const cv::Mat mask = RandomMask(&rng, size, trial % 4 == 0 ? 0.002 : 0.05);
    EXPECT_EQ(SetPixelsBox(mask), cv::boundingRect(mask)) << "trial " << trial;
    // A view of some of the rows and columns, as the feature cutout passes.
    const cv::Rect part(size.width / 3, size.height / 4, size.width - size.width / 3,
                        size.height - size.height / 4);
    EXPECT_EQ(SetPixelsBox(mask(part)), cv::boundingRect(mask(part))) << "trial " << trial;
  }
  EXPECT_TRUE(SetPixelsBox(cv::Mat::zeros(5, 70, CV_8UC1)).empty());
}

}  // namespace
}  // namespace handpose
