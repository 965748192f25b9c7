// The journal of an unfinished build (internal to the builder): a header that
// identifies the build, then the finished blocks in grid order, each its
// entries' fixed-size records followed by the XXH3 checksum of those records.
// A resumed build checks the header and keeps the blocks up to the first one
// that is incomplete or damaged; that one and all after it are rendered again.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "handpose/database/database_format.h"

namespace handpose::internal {

inline constexpr size_t kJournalRecordSize =
    kNumDofs * 4 + 2 * (kNumProportions * 4 + kNumCells + 4 + 1);
inline constexpr size_t kJournalHeaderSize = 32;
inline constexpr size_t kJournalChecksumSize = 8;

void EncodeEntry(const DatabaseEntry& e, uint8_t* out);
DatabaseEntry DecodeEntry(const uint8_t* in);

class BuildJournal {
 public:
  // Opens `path` for a build identified by `digest` of `num_entries` entries.
  // resume: keeps the whole, undamaged blocks of an existing journal of the same
  // build; otherwise an existing journal is an error (it would be lost).
  BuildJournal(const std::string& path, uint64_t digest, uint64_t num_entries, int block_size,
               bool resume);
  ~BuildJournal();
  BuildJournal(const BuildJournal&) = delete;
  BuildJournal& operator=(const BuildJournal&) = delete;

  uint64_t completed() const { return completed_; }
  // The first entry of a damaged block found on resume, or -1 when there was none.
  int64_t damaged_from() const { return damaged_from_; }
  // Appends the next block: block_size entries, fewer only for the last. Flushed.
  void Append(const DatabaseEntry* entries, size_t count);
  // Reads entries [first, first + count) back, `first` on a block boundary and
  // `count` whole blocks (or up to the end). A damaged block throws InputError
  // and is cut from the journal, so that --resume renders it again.
  void Read(uint64_t first, size_t count, DatabaseEntry* out);
  void Remove();  // after the database is in place

  // The size of a complete journal of `num_entries` entries, bytes.
  static uint64_t Bytes(uint64_t num_entries, int block_size);

 private:
  // The file offset of the block starting at `first_entry` (or of the end).
  uint64_t BlockOffset(uint64_t first_entry) const;
  size_t BlockEntries(uint64_t first_entry) const;
  void TruncateAt(uint64_t first_entry);

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t num_entries_ = 0;
  uint64_t block_size_ = 1;
  uint64_t completed_ = 0;
  int64_t damaged_from_ = -1;
};

}  // namespace handpose::internal
