#include "mapped_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "handpose/core/error.h"

namespace handpose::internal {
namespace {

// The mapped ranges the SIGBUS handler knows, with the line it prints for each.
// Fixed storage: the handler may only read memory and call write() and _exit().
constexpr int kSlots = 16;
struct SigbusSlot {
  std::atomic<bool> used{false};
  const uint8_t* begin = nullptr;
  const uint8_t* end = nullptr;
  char message[600] = {};
  size_t length = 0;
};
SigbusSlot g_slots[kSlots];
struct sigaction g_previous {};

extern "C" void OnSigbus(int signal, siginfo_t* info, void* context) {
  const auto* addr = static_cast<const uint8_t*>(info->si_addr);
  for (const SigbusSlot& slot : g_slots) {
    if (slot.used.load() && addr >= slot.begin && addr < slot.end) {
      [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, slot.message, slot.length);
      _exit(kExitBadInput);
    }
  }
  // Not ours: whatever handled it before, or the default (a crash, as it should be).
  if (g_previous.sa_flags & SA_SIGINFO) {
    g_previous.sa_sigaction(signal, info, context);
  } else if (g_previous.sa_handler != SIG_DFL && g_previous.sa_handler != SIG_IGN) {
    g_previous.sa_handler(signal);
  } else {
    std::signal(SIGBUS, SIG_DFL);
    std::raise(SIGBUS);
  }
}

int RegisterSigbus(const std::string& path, const void* begin, size_t size) {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_sigaction = OnSigbus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGBUS, &sa, &g_previous);
    return true;
  }();
  (void)installed;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    SigbusSlot& slot = g_slots[i];
    if (!slot.used.compare_exchange_strong(expected, true)) continue;
    const std::string line = fmt::format(
        "{}: the database file was truncated or rewritten while in use; replace a database "
        "by writing a new file and renaming it over the old one, never in place\n",
        path);
    slot.length = std::min(line.size(), sizeof slot.message);
    std::memcpy(slot.message, line.data(), slot.length);
    slot.begin = static_cast<const uint8_t*>(begin);
    slot.end = slot.begin + size;
    return i;
  }
  return -1;  // more than kSlots databases open: the fault stays a crash
}

int64_t MtimeNs(const struct stat& st) {
  return static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

}  // namespace

MappedFile::MappedFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, fmt::format("cannot read: {}", std::strerror(errno)));
  // Shared: any number of readers; a writer's exclusive request fails (FileInUse).
  flock(fd_, LOCK_SH | LOCK_NB);
  struct stat st {};
  fstat(fd_, &st);
  size_ = static_cast<uint64_t>(st.st_size);
  mtime_ns_ = MtimeNs(st);
}

MappedFile::~MappedFile() {
  if (sigbus_slot_ >= 0) g_slots[sigbus_slot_].used.store(false);
  if (map_ != nullptr) munmap(map_, size_);
  if (fd_ >= 0) ::close(fd_);
}

bool MappedFile::Map() {
  if (size_ == 0) return false;
  void* map = mmap(nullptr, size_, PROT_READ, MAP_SHARED, fd_, 0);
  if (map == MAP_FAILED) return false;
  map_ = map;
  sigbus_slot_ = RegisterSigbus(path_, map_, size_);
  return true;
}

bool MappedFile::Unchanged() const {
  struct stat st {};
  return fstat(fd_, &st) == 0 && static_cast<uint64_t>(st.st_size) == size_ &&
         MtimeNs(st) == mtime_ns_;
}

bool FileInUse(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool in_use = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases the lock if we got it
  return in_use;
}

}  // namespace handpose::internal
