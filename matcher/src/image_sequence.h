// Numbered image files as a stream (internal to the matcher's frame source):
// "frames/%04d.png" names frames/0000.png, frames/0001.png, ... The pattern is
// parsed here, never handed to printf: exactly one %d or %0Nd, and %% for a
// literal percent sign.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace handpose::internal {

struct SequencePattern {
  std::string prefix, suffix;  // around the number
  int width = 0;               // %0Nd: zero-padded to N digits; %d: 0
  std::string Path(int64_t number) const;
};

// nullopt when `spec` has no '%' (not a sequence); throws InputError when it has
// one but is not exactly one %d / %0Nd (with any %% besides).
std::optional<SequencePattern> ParseSequencePattern(const std::string& spec);

class ImageSequence {
 public:
  // Starts at number 0, or 1 when there is no 0. Throws InputError when neither exists.
  ImageSequence(const std::string& spec, const SequencePattern& pattern);
  // The next image, any type as stored; false at the end. An image that exists
  // but cannot be decoded gives an empty Mat (the stream goes on).
  bool Read(cv::Mat* image);
  // Why Read returned false: "" at the plain end, or a gap with later images.
  const std::string& end_reason() const { return end_reason_; }
  int64_t next_number() const { return next_; }

 private:
  // The numbers above `after` that exist (a folder listing), for the end message.
  int64_t CountLater(int64_t after) const;

  std::string spec_;
  SequencePattern pattern_;
  int64_t next_ = 0;
  std::string end_reason_;
};

}  // namespace handpose::internal
