#include "image_sequence.h"

#include <opencv2/imgcodecs.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "handpose/core/error.h"

namespace handpose::internal {
namespace {

bool Exists(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }

}  // namespace

std::string SequencePattern::Path(int64_t number) const {
  return prefix + fmt::format("{:0{}d}", number, width) + suffix;
}

std::optional<SequencePattern> ParseSequencePattern(const std::string& spec) {
  if (spec.find('%') == std::string::npos) return std::nullopt;
  SequencePattern p;
  bool have_number = false;
  std::string* out = &p.prefix;
  const auto bad = [&](const std::string& what) {
    return InputError(spec, fmt::format("{}: an image sequence takes exactly one %d or %0Nd "
                                        "(e.g. frames/%04d.png), and %% for a percent sign",
                                        what));
  };
  for (size_t i = 0; i < spec.size(); ++i) {
    if (spec[i] != '%') {
      *out += spec[i];
      continue;
    }
    if (i + 1 < spec.size() && spec[i + 1] == '%') {
      *out += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    int width = 0;
    if (j < spec.size() && spec[j] == '0') {
      ++j;
      while (j < spec.size() && std::isdigit(static_cast<unsigned char>(spec[j])) && width < 100) {
        width = width * 10 + (spec[j++] - '0');
      }
      if (width < 1 || width > 9) throw bad(fmt::format("'%0{}d' is not a width of 1 to 9", width));
    }
    if (j >= spec.size() || spec[j] != 'd') {
      throw bad(fmt::format("'{}' is not allowed", spec.substr(i, std::min<size_t>(j - i + 1, 8))));
    }
    if (have_number) throw bad("two numbers");
    have_number = true;
    p.width = width;
    out = &p.suffix;
    i = j;
  }
  if (!have_number) throw bad("no number");
  return p;
}

ImageSequence::ImageSequence(const std::string& spec, const SequencePattern& pattern)
    : spec_(spec), pattern_(pattern) {
  if (!Exists(pattern.Path(0))) {
    if (!Exists(pattern.Path(1))) {
      throw InputError(spec, fmt::format("no image of the sequence exists (looked for {} and {})",
                                         pattern.Path(0), pattern.Path(1)));
    }
    next_ = 1;
  }
}

bool ImageSequence::Read(cv::Mat* image) {
  const std::string path = pattern_.Path(next_);
  if (!Exists(path)) {
    if (const int64_t later = CountLater(next_); later > 0) {
      end_reason_ = fmt::format(
          "{} is missing but {} later images exist: the sequence has a gap "
          "and ends there",
          path, later);
    }
    return false;
  }
  ++next_;
  try {
    *image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    *image = cv::Mat();
  }
  return true;
}

int64_t ImageSequence::CountLater(int64_t after) const {
  namespace fs = std::filesystem;
  const fs::path prefix(pattern_.prefix);
  const fs::path dir = prefix.has_parent_path() ? prefix.parent_path() : fs::path(".");
  // The part of the prefix inside the folder: what a file name starts with.
  const std::string stem =
      pattern_.prefix.substr(pattern_.prefix.size() - prefix.filename().string().size());
  int64_t count = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= stem.size() + pattern_.suffix.size() || name.rfind(stem, 0) != 0 ||
        name.compare(name.size() - pattern_.suffix.size(), pattern_.suffix.size(),
                     pattern_.suffix) != 0) {
      continue;
    }
    const std::string digits =
        name.substr(stem.size(), name.size() - stem.size() - pattern_.suffix.size());
    if (digits.empty() || digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), ::isdigit)) {
      continue;
    }
    count += std::stoll(digits) > after;
  }
  return count;
}

}  // namespace handpose::internal
