#include "handpose/matcher/frame_source.h"

#include <dlfcn.h>
#include <unistd.h>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "image_sequence.h"

namespace handpose {
namespace {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Opens `capture` while OpenCV's log (silenced by the tools) goes to a
// temporary file, and returns what the backend said, so that a stream that
// does not open can say why (a missing GStreamer element, a busy device).
std::string OpenAndListen(cv::VideoCapture* capture, const std::string& spec, int index, int api) {
  std::FILE* log = std::tmpfile();
  const int saved = log != nullptr ? dup(STDERR_FILENO) : -1;
  const auto level = cv::utils::logging::getLogLevel();
  if (saved >= 0) {
    std::fflush(stderr);
    dup2(fileno(log), STDERR_FILENO);
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_WARNING);
  }
  try {
    if (index >= 0) {
      capture->open(index, api);
    } else {
      capture->open(spec, api);
    }
  } catch (const cv::Exception&) {
    capture->release();
  }
  std::string said;
  if (saved >= 0) {
    std::fflush(stderr);
    dup2(saved, STDERR_FILENO);
    ::close(saved);
    cv::utils::logging::setLogLevel(level);
    std::rewind(log);
    char line[1024];
    while (std::fgets(line, sizeof line, log) != nullptr) {
      std::string text(line);
      while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.pop_back();
      // OpenCV's lines say what failed ("[ WARN:0@0.01] global cap_gstreamer.cpp:1127 open
      // OpenCV | GStreamer warning: Error opening bin: no element "x""); GLib's
      // assertions around them say nothing to a user.
      const size_t bar = text.find("| ");
      if (bar == std::string::npos) continue;
      text = text.substr(bar + 2);
      if (said.find(text) == std::string::npos) said += (said.empty() ? "" : "; ") + text;
    }
  }
  if (log != nullptr) std::fclose(log);
  return said.substr(0, 300);
}

// What GStreamer itself says of a pipeline description that does not build
// ("no element \"x\""): OpenCV's backend only says that it failed. GStreamer is
// loaded here only for this, so the matcher does not link it.
std::string GstreamerParseError(const std::string& pipeline) {
  void* gst = dlopen("libgstreamer-1.0.so.0", RTLD_NOW | RTLD_LOCAL);
  if (gst == nullptr) return "";
  struct GError {
    uint32_t domain;
    int code;
    char* message;
  };
  using Init = int (*)(int*, char***, GError**);
  using Parse = void* (*)(const char*, GError**);
  using Unref = void (*)(void*);
  using Free = void (*)(GError*);
  const auto init = reinterpret_cast<Init>(dlsym(gst, "gst_init_check"));
  const auto parse = reinterpret_cast<Parse>(dlsym(gst, "gst_parse_launch"));
  const auto unref = reinterpret_cast<Unref>(dlsym(gst, "gst_object_unref"));
  const auto free_error = reinterpret_cast<Free>(dlsym(gst, "g_error_free"));
  std::string said;
  GError* error = nullptr;
  if (init != nullptr && parse != nullptr && init(nullptr, nullptr, &error) != 0) {
    void* element = parse(pipeline.c_str(), &error);
    if (error != nullptr && error->message != nullptr) said = error->message;
    if (element != nullptr && unref != nullptr) unref(element);
  }
  if (error != nullptr && free_error != nullptr) free_error(error);
  return said;
}

}  // namespace

void FrameSourceOptions::Check() const {
  if (!(fps >= 0 && fps <= 10000)) throw InputError("--fps", "must be 0 (the source's) to 10000");
  if (max_size.width < 0 || max_size.height < 0) throw InputError("frame size limit", "negative");
  if (camera_size.width < 0 || camera_size.height < 0 || camera_size.width > 10000 ||
      camera_size.height > 10000) {
    throw InputError("--camera-size", "must be WxH within 1..10000");
  }
  if (!(camera_fps >= 0 && camera_fps <= 1000)) {
    throw InputError("--camera-fps", "must be 0 (the camera's) to 1000");
  }
}

void FrameSource::ApplyCameraControls() {
  const FrameSourceOptions& o = options_;
  const auto ask = [this](int property, double value, const char* what) {
    if (!capture_.set(property, value)) LogWarning("{}: the camera refuses {}", spec_, what);
  };
  if (o.camera_size.area() > 0) {
    ask(cv::CAP_PROP_FRAME_WIDTH, o.camera_size.width, "--camera-size");
    ask(cv::CAP_PROP_FRAME_HEIGHT, o.camera_size.height, "--camera-size");
    const cv::Size got(static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH)),
                       static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT)));
    if (got != o.camera_size) {
      LogWarning("{}: asked for {}x{}, the camera gives {}x{}", spec_, o.camera_size.width,
                 o.camera_size.height, got.width, got.height);
    }
  }
  if (o.camera_fps > 0) {
    ask(cv::CAP_PROP_FPS, o.camera_fps, "--camera-fps");
    const double got = capture_.get(cv::CAP_PROP_FPS);
    if (std::abs(got - o.camera_fps) > 0.01 * o.camera_fps) {
      LogWarning("{}: asked for {:.4g} fps, the camera gives {:.4g}", spec_, o.camera_fps, got);
    }
  }
  if (o.lock_exposure) {
    // OpenCV's V4L2 backend passes these to V4L2_CID_EXPOSURE_AUTO (1: manual)
    // and V4L2_CID_AUTO_WHITE_BALANCE as they are.
    ask(cv::CAP_PROP_AUTO_EXPOSURE, 1, "to lock its exposure");
    ask(cv::CAP_PROP_AUTO_WB, 0, "to lock its white balance");
  }
}

FrameSource::~FrameSource() = default;
FrameSource::FrameSource(FrameSource&&) noexcept = default;

FrameSource::FrameSource(const std::string& spec, const FrameSourceOptions& options)
    : spec_(spec), options_(options) {
  options_.Check();
  if (spec.empty()) throw InputError("camera source", "empty");
  const bool index = std::all_of(spec.begin(), spec.end(), ::isdigit);
  std::string said;
  if (index || spec.rfind("/dev/video", 0) == 0) {
    live_ = v4l2_ = true;
    const std::string device = index ? "/dev/video" + spec : spec;
    if (access(device.c_str(), F_OK) != 0) throw InputError(spec, "no such camera device");
    if (access(device.c_str(), R_OK | W_OK) != 0) {
      throw InputError(spec, "no permission to open the camera (is the user in group video?)");
    }
    said = OpenAndListen(&capture_, spec, index ? std::stoi(spec) : -1, cv::CAP_V4L2);
    if (capture_.isOpened()) ApplyCameraControls();
  } else if (options_.camera_size.area() > 0 || options_.camera_fps > 0 || options_.lock_exposure) {
    throw InputError(spec,
                     "--camera-size, --camera-fps and --lock-exposure are for V4L2 cameras "
                     "(/dev/videoN); a GStreamer pipeline sets them in its caps and elements");
  } else if (spec.find('!') != std::string::npos) {
    live_ = true;
    said = OpenAndListen(&capture_, spec, -1, cv::CAP_GSTREAMER);
    if (!capture_.isOpened()) {
      if (const std::string reason = GstreamerParseError(spec); !reason.empty()) said = reason;
    }
  } else if (const auto pattern = internal::ParseSequencePattern(spec)) {
    sequence_ = std::make_unique<internal::ImageSequence>(spec, *pattern);
  } else {
    if (!std::ifstream(spec)) throw InputError(spec, "no such video file");
    said = OpenAndListen(&capture_, spec, -1, cv::CAP_FFMPEG);
  }
  if (!sequence_ && !capture_.isOpened()) {
    throw InputError(spec, said.empty()
                               ? "cannot open the stream (unsupported format, codec or device?)"
                               : "cannot open the stream: " + said);
  }
  cv::Mat raw;
  if (!ReadRaw(&raw) || raw.empty()) {
    throw InputError(spec, "the stream has no frames (unreadable or empty video?)");
  }
  native_size_ = raw.size();
  first_ = ToBgr8(raw, spec);  // an unusable pixel type is an error here, at the start
  FitWithin(options_.max_size.area() > 0 ? options_.max_size : first_.size(), &first_);
  size_ = first_.size();
  have_first_ = true;
  start_ns_ = NowNs();
  const double video_fps = capture_.isOpened() ? capture_.get(cv::CAP_PROP_FPS) : 0;
  if (live_) {
    fps_source_ = "the clock";
    if (video_fps > 0 && video_fps < 10000) fps_ = video_fps;
  } else if (options_.fps > 0) {
    fps_ = options_.fps;
    fps_source_ = "--fps";
  } else if (sequence_) {
    // OpenCV reports 1 fps for image sequences: a sequence has no rate of its own.
    fps_source_ = "the default for image sequences; --fps sets it";
  } else if (video_fps > 0 && video_fps < 10000) {
    fps_ = video_fps;
    fps_source_ = "the video";
  } else {
    fps_source_ = "a default: the video states no rate; --fps sets it";
  }
}

bool FrameSource::ReadRaw(cv::Mat* image) {
  if (!GrabRaw()) return false;
  RetrieveRaw(image);
  return true;
}

bool FrameSource::GrabRaw() {
  if (sequence_) {
    const bool ok = sequence_->Read(&grabbed_);
    if (!ok) end_reason_ = sequence_->end_reason();
    return ok;
  }
  bool ok = false;
  try {
    ok = capture_.grab();
  } catch (const cv::Exception& e) {
    end_reason_ = std::string("the stream failed: ") + e.what();
    return false;
  }
  if (!ok && live_) end_reason_ = "the camera stopped delivering frames";
  return ok;
}

void FrameSource::RetrieveRaw(cv::Mat* image) {
  if (sequence_) {
    *image = grabbed_;
    grabbed_ = cv::Mat();
    return;
  }
  try {
    if (!capture_.retrieve(*image)) image->release();
  } catch (const cv::Exception&) {
    image->release();  // an undecodable frame: empty, the stream goes on
  }
}

std::optional<long long> FrameSource::dropped() const {
  if (!v4l2_) return std::nullopt;
  return dropped_;
}

void FrameSource::CountDrops() {
  if (!v4l2_) return;
  // The V4L2 buffer's timestamp, ms (0 before the first).
  const double device_ms = capture_.get(cv::CAP_PROP_POS_MSEC);
  if (device_ms > 0 && last_device_ms_ > 0 && device_ms > last_device_ms_ && fps_ > 0) {
    const double periods = (device_ms - last_device_ms_) * 1e-3 * fps_;
    if (periods > 1.5) dropped_ += std::lround(periods) - 1;
  }
  if (device_ms > 0) last_device_ms_ = device_ms;
}

cv::Mat FrameSource::Prepare(const cv::Mat& raw) {
  if (raw.empty()) return {};
  cv::Mat bgr;
  try {
    bgr = ToBgr8(raw, spec_);
  } catch (const InputError&) {
    return {};
  }
  if (bgr.data == raw.data) bgr = bgr.clone();  // the capture reuses its buffer
  FitWithin(options_.max_size.area() > 0 ? options_.max_size : bgr.size(), &bgr);
  return bgr;
}

bool FrameSource::Grab() {
  if (!have_first_ && !GrabRaw()) return false;
  grabbed_ns_ = NowNs();
  return true;
}

void FrameSource::Retrieve(cv::Mat* frame, double* time_s) {
  if (have_first_) {
    have_first_ = false;
    *frame = first_;
    first_ = cv::Mat();
  } else {
    cv::Mat raw;
    RetrieveRaw(&raw);
    *frame = Prepare(raw);
  }
  CountDrops();
  if (time_s != nullptr) {
    // A camera's frame is as old as its grab: the first at 0, the stream's start.
    *time_s =
        live_ ? (frames_read_ == 0 ? 0.0 : (grabbed_ns_ - start_ns_) * 1e-9) : frames_read_ / fps_;
  }
  ++frames_read_;
}

bool FrameSource::Read(cv::Mat* frame, double* time_s) {
  if (!Grab()) return false;
  Retrieve(frame, time_s);
  return true;
}

}  // namespace handpose
