#include "view_sink.h"

#include <dlfcn.h>

#include <opencv2/highgui.hpp>

#include <fmt/format.h>
#include <cstdlib>
#include <filesystem>

#include "handpose/core/error.h"

namespace handpose::cli {
namespace {

constexpr char kWindow[] = "handmatch";

int FourccOf(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".avi") return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  if (ext == ".mp4") return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  throw InputError(path, "--record writes .avi (MJPEG) or .mp4 (MPEG-4) videos");
}

}  // namespace

void CheckVideoPath(const std::string& path) {
  FourccOf(path);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder)) {
    throw InputError(path, "cannot write the video: no such folder");
  }
}

void RequireDisplay() {
  if (const char* qpa = std::getenv("QT_QPA_PLATFORM"); qpa != nullptr && *qpa != '\0') return;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw EnvironmentError("--show", "no display: DISPLAY is not set");
  }
  // Checked with libX11 itself, loaded only for this.
  void* x11 = dlopen("libX11.so.6", RTLD_NOW | RTLD_LOCAL);
  if (x11 == nullptr) throw EnvironmentError("--show", "libX11 is not installed");
  using Open = void* (*)(const char*);
  using Close = int (*)(void*);
  const auto open = reinterpret_cast<Open>(dlsym(x11, "XOpenDisplay"));
  const auto close = reinterpret_cast<Close>(dlsym(x11, "XCloseDisplay"));
  void* connection = open != nullptr ? open(display) : nullptr;
  if (connection != nullptr && close != nullptr) close(connection);
  if (connection == nullptr) {
    throw EnvironmentError("--show", fmt::format("cannot reach the display '{}'", display));
  }
}

ViewSink::ViewSink(const ViewSinkOptions& options, OperatorView* view) : o_(options), view_(view) {
  // The picture alone, without the GUI backend's toolbar and zoom.
  if (o_.show) cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  if (o_.record.empty()) return;
  const int fourcc = FourccOf(o_.record);
  if (!video_.open(o_.record, cv::CAP_FFMPEG, fourcc, o_.record_fps, view_->size(), true)) {
    throw InputError(o_.record, "cannot write the video");
  }
}

void ViewSink::Consume(FrameResult* r) {
  const auto now = std::chrono::steady_clock::now();
  if (last_) {
    const double dt = std::chrono::duration<double>(now - *last_).count();
    interval_s_ = interval_s_ > 0 ? 0.9 * interval_s_ + 0.1 * dt : dt;
  }
  last_ = now;
  const cv::Mat& picture = view_->Compose(*r, interval_s_ > 0 ? 1 / interval_s_ : 0);
  if (video_.isOpened()) video_.write(picture);
  if (o_.show) Show(picture);
}

void ViewSink::Show(const cv::Mat& picture) {
  cv::imshow(kWindow, picture);
  HandleKey(cv::waitKey(1));
  if (!paused_) return;
  while (paused_ && (o_.stop == nullptr || o_.stop->load() == 0)) HandleKey(cv::waitKey(30));
  // The pause is not the pipeline's time.
  last_ = std::chrono::steady_clock::now();
}

void ViewSink::HandleKey(int key) {
  key &= 0xff;
  if (key == 'q' || key == 27) {
    paused_ = false;
    if (o_.stop != nullptr) {
      int none = 0;
      o_.stop->compare_exchange_strong(none, 1);
    }
  } else if (key == 'p' || key == ' ') {
    paused_ = !paused_;
  } else if (key == 'b' && o_.recapture != nullptr) {
    o_.recapture->store(1);
  }
}

}  // namespace handpose::cli
