#include "handpose/robot/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace handpose {
namespace {

speed_t Speed(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      return B0;
  }
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool SerialPort::ValidBaud(int baud) { return Speed(baud) != B0; }

SerialPort::~SerialPort() { Close(); }

void SerialPort::Fail(const std::string& what) {
  const std::string message = device_ + ": " + what;
  Close();
  throw LinkError(message);
}

void SerialPort::Open(const std::string& device, int baud) {
  Close();
  device_ = device;
  if (!ValidBaud(baud)) Fail("unsupported baud rate " + std::to_string(baud));
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) Fail(std::string("cannot open: ") + std::strerror(errno));
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) Fail(std::string("not a serial line: ") + std::strerror(errno));
  cfmakeraw(&tio);
  tio.c_cflag &= ~(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, no modem control
  cfsetispeed(&tio, Speed(baud));
  cfsetospeed(&tio, Speed(baud));
  if (tcsetattr(fd_, TCSANOW, &tio) != 0)
    Fail(std::string("cannot configure: ") + std::strerror(errno));
}

void SerialPort::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialPort::DiscardInput() {
  if (fd_ >= 0) tcflush(fd_, TCIFLUSH);
}

void SerialPort::Write(std::string_view bytes, double timeout_s) {
  if (fd_ < 0) throw LinkError(device_ + ": not open");
  const double deadline = Now() + timeout_s;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR)
      Fail(std::string("write failed: ") + std::strerror(errno));
    if (Now() > deadline) Fail("write timed out");
    pollfd p{fd_, POLLOUT, 0};
    poll(&p, 1, 10);
  }
}

std::string SerialPort::ReadUntil(std::string_view suffix, double timeout_s) {
  if (fd_ < 0) throw LinkError(device_ + ": not open");
  const double deadline = Now() + timeout_s;
  std::string text;
  char buf[256];
  while (!(text.size() >= suffix.size() &&
           text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0)) {
    const double left = deadline - Now();
    if (left <= 0) Fail("no reply within " + std::to_string(timeout_s) + " s");
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left * 1000) + 1);
    if (ready < 0 && errno != EINTR) Fail(std::string("poll failed: ") + std::strerror(errno));
    if (ready <= 0) continue;
    if (p.revents & (POLLERR | POLLNVAL)) Fail("line error");
    const ssize_t n = ::read(fd_, buf, sizeof(buf));
    if (n > 0) {
      text.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      Fail(n == 0 ? "the line was closed" : std::string("read failed: ") + std::strerror(errno));
    } else if (p.revents & POLLHUP) {
      Fail("the line was hung up");
    }
  }
  return text;
}

}  // namespace handpose
