// A serial line through termios: raw, 8 data bits, no parity, 1 stop bit, no
// flow control, at a chosen baud rate. Works the same on a USB adapter and on a
// pseudo-terminal (where the baud rate is accepted and ignored).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace handpose {

// The line failed: could not be opened, closed under us, or a reply timed out.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Throws LinkError ("DEVICE: reason"). Baud: 1200 to 230400.
  void Open(const std::string& device, int baud);
  void Close();
  bool is_open() const { return fd_ >= 0; }

  void Write(std::string_view bytes, double timeout_s);
  // Reads until the received text ends with `suffix`; returns all of it.
  std::string ReadUntil(std::string_view suffix, double timeout_s);
  // Discards whatever has arrived and not been read.
  void DiscardInput();

  static bool ValidBaud(int baud);

 private:
  [[noreturn]] void Fail(const std::string& what);
  int fd_ = -1;
  std::string device_;
};

}  // namespace handpose
