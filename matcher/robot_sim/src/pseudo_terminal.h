// The simulator's serial line (internal to handpose_robot_sim): the master side
// of a pseudo-terminal in raw mode, optionally reachable through a symlink.
#pragma once

#include <string>

namespace handpose::internal {

class PseudoTerminal {
 public:
  // Throws EnvironmentError when no pseudo-terminal can be opened, InputError
  // when the link cannot be made.
  explicit PseudoTerminal(const std::string& link_path);
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  const std::string& path() const { return path_; }  // /dev/pts/N
  // Writes all of `text`, waiting while the line is full; gives up when the host
  // has gone (the hangup shows in Wait).
  void Write(const std::string& text);

  enum class Event { kData, kHangup, kQuiet };
  // Waits up to `timeout_ms` for bytes; kData puts them in *bytes.
  Event Wait(int timeout_ms, std::string* bytes);

 private:
  int master_ = -1;
  std::string path_, link_path_;
};

}  // namespace handpose::internal
