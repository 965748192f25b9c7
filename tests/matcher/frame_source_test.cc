#include "handpose/matcher/frame_source.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "handpose/core/error.h"
#include "image_sequence.h"
#include "test_paths.h"

namespace handpose {
namespace {

TEST(SequencePattern, OneNumberAndNothingElse) {
  const auto p = internal::ParseSequencePattern("frames/img_%04d.png");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->Path(7), "frames/img_0007.png");
  EXPECT_EQ(internal::ParseSequencePattern("a/%d.png")->Path(123), "a/123.png");
  EXPECT_EQ(internal::ParseSequencePattern("100%%/%02d.png")->Path(3), "100%/03.png");
  EXPECT_FALSE(internal::ParseSequencePattern("video.avi").has_value());
  for (const char* bad : {"%s.png", "%n%04d.png", "%d%d.png", "%x.png", "%.png", "%0d.png",
                          "%010d.png", "%5d.png", "x%"}) {
    EXPECT_THROW(internal::ParseSequencePattern(bad), InputError) << bad;
  }
}

// A sequence of frames in `type`, one of them missing when `gap` >= 0.
std::string WriteSequence(const std::string& name, int type, cv::Size size, int gap = -1) {
  const std::string dir = test::TempPath(name);
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 6; ++i) {
    if (i == gap) continue;
    cv::Mat m(size, type, cv::Scalar::all(CV_MAT_DEPTH(type) == CV_16U ? 257 * 40 * i : 40 * i));
    cv::imwrite(dir + cv::format("/%04d.png", i), m);
  }
  return dir + "/%04d.png";
}

TEST(FrameSource, AnyPixelTypeComesOutAsBgr8) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    FrameSource s(WriteSequence("type" + std::to_string(type), type, {64, 48}));
    cv::Mat frame;
    double t = -1;
    for (int i = 0; i < 6; ++i) {
      ASSERT_TRUE(s.Read(&frame, &t)) << type;
      EXPECT_EQ(frame.type(), CV_8UC3);
      EXPECT_EQ(frame.at<cv::Vec3b>(10, 10)[1], 40 * i) << type;
      EXPECT_DOUBLE_EQ(t, i / 30.0);  // the default rate of a sequence
    }
    EXPECT_FALSE(s.Read(&frame));
    EXPECT_EQ(s.end_reason(), "");
  }
}

TEST(FrameSource, LargeFramesAreScaledToTheWorkingSize) {
  FrameSourceOptions o;
  o.max_size = {320, 240};
  o.fps = 10;
  FrameSource s(WriteSequence("large", CV_8UC3, {1600, 1000}), o);
  EXPECT_EQ(s.native_size(), cv::Size(1600, 1000));
  EXPECT_EQ(s.size(), cv::Size(320, 200));
  cv::Mat frame;
  double t = 0;
  ASSERT_TRUE(s.Read(&frame, &t) && s.Read(&frame, &t));
  EXPECT_EQ(frame.size(), cv::Size(320, 200));
  EXPECT_DOUBLE_EQ(t, 0.1);
}

TEST(FrameSource, AGapEndsTheSequenceAndSaysWhere) {
  const std::string pattern = WriteSequence("gap", CV_8UC3, {32, 32}, 3);
  FrameSource s(pattern);
  cv::Mat frame;
  int n = 0;
  while (s.Read(&frame)) ++n;
  EXPECT_EQ(n, 3);
  EXPECT_NE(s.end_reason().find("0003.png is missing but 2 later images exist"), std::string::npos)
      << s.end_reason();
}

}  // namespace
}  // namespace handpose
