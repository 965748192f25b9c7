// The journal of an unfinished build (internal to the builder): a header that
// identifies the build, then fixed-size records of finished entries, appended a
// block at a time. A resumed build checks the header and keeps whole blocks.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "handpose/database/database_format.h"

namespace handpose::internal {

inline constexpr size_t kJournalRecordSize =
    kNumDofs * 4 + 2 * (kNumProportions * 4 + kNumCells + 4 + 1);

void EncodeEntry(const DatabaseEntry& e, uint8_t* out);
DatabaseEntry DecodeEntry(const uint8_t* in);

class BuildJournal {
 public:
  // Opens `path` for a build identified by `digest` of `num_entries` entries.
  // resume: keeps the whole blocks of an existing journal of the same build;
  // otherwise an existing journal is an error (it would be lost).
  BuildJournal(const std::string& path, uint64_t digest, uint64_t num_entries, int block_size,
               bool resume);
  ~BuildJournal();
  BuildJournal(const BuildJournal&) = delete;
  BuildJournal& operator=(const BuildJournal&) = delete;

  uint64_t completed() const { return completed_; }
  void Append(const DatabaseEntry* entries, size_t count);  // flushed to the file
  // Reads entries [first, first + count) back.
  void Read(uint64_t first, size_t count, DatabaseEntry* out);
  void Remove();  // after the database is in place

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t completed_ = 0;
};

}  // namespace handpose::internal
