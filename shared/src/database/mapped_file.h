// A database file held open for reading (internal to the database module): a
// shared advisory lock for as long as it is open, so that the builder's writers
// refuse to replace it in place; the read-only memory map; and a SIGBUS handler
// that turns a fault on the map (the file truncated under us) into one line
// naming the file instead of a crash.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>

namespace handpose::internal {

class MappedFile {
 public:
  // Opens `path` read-only and takes the shared lock. Throws InputError.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  uint64_t size() const { return size_; }
  // Maps the whole file; false (errno set) when it cannot be mapped.
  bool Map();
  const uint8_t* data() const { return static_cast<const uint8_t*>(map_); }
  bool mapped() const { return map_ != nullptr; }
  // False when the file was written or truncated since it was opened.
  bool Unchanged() const;

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
  void* map_ = nullptr;
  int64_t mtime_ns_ = 0;
  int sigbus_slot_ = -1;
};

// True when some process holds a lock on the file at `path` (a matcher has it
// open); false when it does not exist or nobody does.
bool FileInUse(const std::string& path);

}  // namespace handpose::internal
