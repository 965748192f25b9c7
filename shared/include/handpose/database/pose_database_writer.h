// Streams entries into a new pose database in blocks. The file is written at
// "<path>.partial" and renamed to <path> only by Finish(), so a crash or a kill
// never leaves a half-written database where a good one is expected.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "handpose/database/database_format.h"

namespace handpose {

// The size of the database file of `num_entries` entries and this header, bytes
// (an upper bound: the datasets, their alignment and the metadata).
uint64_t DatabaseFileBytes(uint64_t num_entries, const DatabaseHeader& header);

// Checks, before any work is done, that a database of `num_entries` entries can
// be written at `path`: it is not a folder, its folder exists and is writable,
// no running program has a database open there, and the file system has room
// for it plus `extra_bytes` (e.g. a build journal still to be written). Throws
// InputError, or EnvironmentError when there is not enough room.
void CheckDatabaseOutput(const std::string& path, uint64_t num_entries,
                         const DatabaseHeader& header, uint64_t extra_bytes = 0);

class PoseDatabaseWriter {
 public:
  // Creates the partial file with all datasets allocated for `num_entries`.
  // Throws InputError naming the path when it cannot be created or a running
  // program has a database open at `path`, EnvironmentError when the disk is full.
  PoseDatabaseWriter(const std::string& path, const DatabaseHeader& header, uint64_t num_entries);
  ~PoseDatabaseWriter();  // unfinished: closes and removes the partial file
  PoseDatabaseWriter(const PoseDatabaseWriter&) = delete;
  PoseDatabaseWriter& operator=(const PoseDatabaseWriter&) = delete;

  // Writes the next entries, in order.
  void Append(std::span<const DatabaseEntry> entries);
  // Writes the indexes and the checksums, flushes, closes and renames into place
  // (the cell index takes about 30 s for 771k entries).
  // All num_entries must have been appended. On any error the partial file is
  // removed and nothing is left open.
  void Finish();

  uint64_t written() const { return written_; }
  uint64_t num_entries() const { return num_entries_; }
  const std::string& partial_path() const { return partial_path_; }

 private:
  void CreateFile(const DatabaseHeader& header);
  void CreateDatasets();
  void WriteIndex();      // the proportion index
  void WriteCellIndex();  // cell_index.h
  void Abandon();         // closes everything and removes the partial file
  struct Handles;
  std::string path_, partial_path_;
  uint64_t num_entries_ = 0, written_ = 0;
  Handles* h_ = nullptr;
};

}  // namespace handpose
