// Streams entries into a new pose database in blocks. The file is written at
// "<path>.partial" and renamed to <path> only by Finish(), so a crash or a kill
// never leaves a half-written database where a good one is expected.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "handpose/database/database_format.h"

namespace handpose {

class PoseDatabaseWriter {
 public:
  // Creates the partial file with all datasets allocated for `num_entries`.
  // Throws InputError naming the path when it cannot be created.
  PoseDatabaseWriter(const std::string& path, const DatabaseHeader& header, uint64_t num_entries);
  ~PoseDatabaseWriter();  // unfinished: closes and removes the partial file
  PoseDatabaseWriter(const PoseDatabaseWriter&) = delete;
  PoseDatabaseWriter& operator=(const PoseDatabaseWriter&) = delete;

  // Writes the next entries, in order.
  void Append(std::span<const DatabaseEntry> entries);
  // Flushes, closes and renames into place. All num_entries must have been appended.
  void Finish();

  uint64_t written() const { return written_; }
  uint64_t num_entries() const { return num_entries_; }
  const std::string& partial_path() const { return partial_path_; }

 private:
  struct Handles;
  std::string path_, partial_path_;
  uint64_t num_entries_ = 0, written_ = 0;
  Handles* h_ = nullptr;
};

}  // namespace handpose
