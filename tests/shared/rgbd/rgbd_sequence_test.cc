#include "handpose/rgbd/rgbd_sequence.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string TempDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

RgbdFrame TestFrame(long long index) {
  RgbdFrame f;
  f.index = index;
  f.time_s = index / 30.0;
  f.bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30 + index));
  f.depth = cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000 + index));
  f.depth.at<uint16_t>(5, 7) = 0;  // a hole
  return f;
}

RgbdIntrinsics Small() {
  RgbdIntrinsics k;
  k.width = 64, k.height = 48, k.fx = k.fy = 50, k.cx = 31.5, k.cy = 23.5;
  return k;
}

TEST(RgbdSequence, WritesAndReadsFramesExactly) {
  const std::string dir = TempDir("rgbd_roundtrip");
  RgbdSequenceWriter w(dir, Small());
  for (int i = 0; i < 3; ++i) w.Write(TestFrame(i));
  // Not a sequence before Finish(): no associations yet.
  EXPECT_THROW(RgbdSequence::Open(dir), InputError);
  w.Finish();
  const RgbdSequence s = RgbdSequence::Open(dir);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.intrinsics().fx, 50);
  const RgbdFrame f = s.Read(2);
  EXPECT_NEAR(f.time_s, 2 / 30.0, 1e-6);
  EXPECT_EQ(cv::norm(f.bgr, TestFrame(2).bgr, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(f.depth, TestFrame(2).depth, cv::NORM_INF), 0);
}

TEST(RgbdSequence, RefusesOtherVersionsAndBadImages) {
  const std::string dir = TempDir("rgbd_bad");
  RgbdSequenceWriter w(dir, Small());
  w.Write(TestFrame(0));
  w.Finish();
  // A depth image that is not 16-bit.
  cv::Mat eight(48, 64, CV_8UC1, cv::Scalar(3));
  cv::imwrite(dir + "/depth/000000.png", eight);
  try {
    RgbdSequence::Open(dir).Read(0);
    FAIL() << "an 8-bit depth image was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth/000000.png: a depth image must be one 16-bit"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir + "/rgbd.json") << R"({"format": "handpose-rgbd", "version": 7})";
  try {
    RgbdSequence::Open(dir);
    FAIL() << "version 7 was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handpose
