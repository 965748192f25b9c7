#include "handpose/builder/progress_bar.h"

#include <unistd.h>

#include <fmt/format.h>

namespace handpose {
namespace {

std::string Duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressBar::ProgressBar(uint64_t total, std::string unit, uint64_t done, std::FILE* out)
    : total_(total),
      start_done_(done),
      unit_(std::move(unit)),
      out_(out),
      terminal_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      last_done_(done) {}

void ProgressBar::Update(uint64_t done) {
  last_done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (terminal_ ? 0.2 : 10.0)) return;
  last_draw_ = now;
  Draw(done, false);
}

void ProgressBar::Finish() { Draw(last_done_, true); }

void ProgressBar::Draw(uint64_t done, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? (done - start_done_) / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : -1;
  const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  const std::string numbers =
      fmt::format("{:5.1f}% {}/{} {} {:.0f}/s elapsed {} ETA {}", 100 * fraction, done, total_,
                  unit_, rate, Duration(elapsed), final ? "0:00" : Duration(eta));
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(out_, "\r[%s%s] %s%s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), numbers.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_, "progress: %s\n", numbers.c_str());
  }
  std::fflush(out_);
}

}  // namespace handpose
