#include "pseudo_terminal.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "handpose/core/error.h"

namespace handpose::internal {

PseudoTerminal::PseudoTerminal(const std::string& link_path) : link_path_(link_path) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    throw EnvironmentError("/dev/ptmx",
                           fmt::format("cannot open a pseudo-terminal: {}", std::strerror(errno)));
  }
  path_ = ptsname(master_);
  // Raw line discipline on the pair (on Linux the master's settings are the
  // slave's): no echo, no CR/LF translation, so every byte is the protocol's.
  termios tio{};
  tcgetattr(master_, &tio);
  cfmakeraw(&tio);
  tcsetattr(master_, TCSANOW, &tio);
  if (!link_path_.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path_, ec);
    std::filesystem::create_symlink(path_, link_path_, ec);
    if (ec) throw InputError(link_path_, "cannot create the link: " + ec.message());
  }
}

PseudoTerminal::~PseudoTerminal() {
  if (!link_path_.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path_, ec);
  }
  if (master_ >= 0) close(master_);
}

void PseudoTerminal::Write(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(master_, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    } else {
      return;
    }
  }
}

PseudoTerminal::Event PseudoTerminal::Wait(int timeout_ms, std::string* bytes) {
  pollfd p{master_, POLLIN, 0};
  poll(&p, 1, timeout_ms);
  if (p.revents & POLLIN) {
    char buf[256];
    const ssize_t n = read(master_, buf, sizeof(buf));
    if (n > 0) {
      bytes->assign(buf, static_cast<size_t>(n));
      return Event::kData;
    }
  }
  return (p.revents & POLLHUP) ? Event::kHangup : Event::kQuiet;
}

}  // namespace handpose::internal
