// RGB-D frames on disk (docs/rgbd.md): a folder with rgbd.json (the colour
// camera's intrinsics, the depth unit, the frame rate), associations.txt (one
// line per frame, "TIME rgb/NNNNNN.png TIME depth/NNNNNN.png", the TUM RGB-D
// benchmark's association format), colour PNGs and 16-bit depth PNGs
// registered to the colour image (0: no depth). A TUM sequence with an
// rgbd.json beside its associations reads as it is.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handpose {

inline constexpr int kRgbdFormatVersion = 1;

// The colour camera the depth is registered to (pinhole, pixels).
struct RgbdIntrinsics {
  int width = 640, height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  double depth_units_per_m = 1000;  // depth PNG value of one metre (1000: mm; TUM: 5000)
  double fps = 30;
  void Check(const std::string& source) const;  // throws InputError
};

struct RgbdFrame {
  long long index = 0;
  double time_s = 0;
  cv::Mat bgr;        // CV_8UC3
  cv::Mat depth;      // CV_16UC1, registered to bgr, depth_units_per_m per metre; 0 = none
  std::string error;  // non-empty: the frame could not be read (bgr and depth are empty)
};

// A recorded sequence, read frame by frame. Every error names the file.
class RgbdSequence {
 public:
  // Reads DIR/rgbd.json and DIR/associations.txt; InputError when either is
  // missing or malformed, or of another format or version.
  static RgbdSequence Open(const std::string& dir);
  const RgbdIntrinsics& intrinsics() const { return intrinsics_; }
  size_t size() const { return entries_.size(); }
  // Frame i; InputError naming the image when it is missing, unreadable, of
  // another size than rgbd.json says, or (depth) not one 16-bit channel.
  RgbdFrame Read(size_t i) const;

 private:
  struct Entry {
    double time_s;
    std::string rgb, depth;  // paths relative to dir_
  };
  std::string dir_;
  RgbdIntrinsics intrinsics_;
  std::vector<Entry> entries_;
};

// Writes a sequence in that format: rgbd.json at once, frames as they come,
// associations.txt on Finish() (through a .partial file, so that a stopped
// writer leaves no sequence that looks whole).
class RgbdSequenceWriter {
 public:
  RgbdSequenceWriter(const std::string& dir, const RgbdIntrinsics& intrinsics);
  void Write(const RgbdFrame& frame);
  void Finish();

 private:
  std::string dir_;
  RgbdIntrinsics intrinsics_;
  std::string associations_;
};

}  // namespace handpose
