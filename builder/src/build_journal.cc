#include "build_journal.h"

#include <fmt/format.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "handpose/core/error.h"

namespace handpose::internal {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'J', 'O', 'U', 'R', 'N', '1'};
struct JournalHeader {
  char magic[8];
  uint64_t digest;
  uint64_t num_entries;
  uint64_t block_size;
};
static_assert(sizeof(JournalHeader) == 32);

}  // namespace

void EncodeEntry(const DatabaseEntry& e, uint8_t* out) {
  std::memcpy(out, e.angles.data(), kNumDofs * 4);
  out += kNumDofs * 4;
  for (const StoredView& v : e.views) {
    std::memcpy(out, v.proportions.data(), kNumProportions * 4);
    out += kNumProportions * 4;
    std::memcpy(out, v.cells.data(), kNumCells);
    out += kNumCells;
    std::memcpy(out, &v.hand_area, 4);
    out += 4;
    *out++ = v.status;
  }
}

DatabaseEntry DecodeEntry(const uint8_t* in) {
  DatabaseEntry e;
  std::memcpy(e.angles.data(), in, kNumDofs * 4);
  in += kNumDofs * 4;
  for (StoredView& v : e.views) {
    std::memcpy(v.proportions.data(), in, kNumProportions * 4);
    in += kNumProportions * 4;
    std::memcpy(v.cells.data(), in, kNumCells);
    in += kNumCells;
    std::memcpy(&v.hand_area, in, 4);
    in += 4;
    v.status = *in++;
  }
  return e;
}

BuildJournal::BuildJournal(const std::string& path, uint64_t digest, uint64_t num_entries,
                           int block_size, bool resume)
    : path_(path) {
  namespace fs = std::filesystem;
  const JournalHeader want = {{}, digest, num_entries, static_cast<uint64_t>(block_size)};
  JournalHeader header = want;
  std::memcpy(header.magic, kMagic, 8);
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists && !resume) {
    throw InputError(path,
                     "an interrupted build left this journal: pass --resume to continue "
                     "it, or delete it to start over");
  }
  if (exists) {
    file_ = std::fopen(path.c_str(), "r+b");
    if (file_ == nullptr)
      throw InputError(path, fmt::format("cannot open: {}", std::strerror(errno)));
    JournalHeader have{};
    if (std::fread(&have, sizeof have, 1, file_) != 1 || std::memcmp(have.magic, kMagic, 8) != 0) {
      throw InputError(path, "not a build journal");
    }
    if (have.digest != want.digest || have.num_entries != want.num_entries ||
        have.block_size != want.block_size) {
      throw InputError(path,
                       "this journal is of another build (grid, mesh, rig, shape, shard or "
                       "version differ); delete it to start over");
    }
    const uint64_t records = (fs::file_size(path) - sizeof have) / kJournalRecordSize;
    completed_ = std::min<uint64_t>(records - records % block_size, num_entries);
    if (records >= num_entries) completed_ = num_entries;
    // Drop a block that was being written when the build stopped.
    fs::resize_file(path, sizeof have + completed_ * kJournalRecordSize);
    std::fseek(file_, 0, SEEK_END);
  } else {
    file_ = std::fopen(path.c_str(), "w+b");
    if (file_ == nullptr) {
      throw InputError(
          path, fmt::format("cannot create: {} (does the folder exist?)", std::strerror(errno)));
    }
    if (std::fwrite(&header, sizeof header, 1, file_) != 1 || std::fflush(file_) != 0) {
      throw InputError(path, "cannot write (disk full?)");
    }
  }
}

BuildJournal::~BuildJournal() {
  if (file_ != nullptr) std::fclose(file_);
}

void BuildJournal::Append(const DatabaseEntry* entries, size_t count) {
  std::vector<uint8_t> bytes(count * kJournalRecordSize);
  for (size_t i = 0; i < count; ++i) EncodeEntry(entries[i], &bytes[i * kJournalRecordSize]);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() ||
      std::fflush(file_) != 0) {
    throw InputError(path_, "cannot write the journal (disk full?)");
  }
  completed_ += count;
}

void BuildJournal::Read(uint64_t first, size_t count, DatabaseEntry* out) {
  HANDPOSE_CHECK(first + count <= completed_);
  std::vector<uint8_t> bytes(count * kJournalRecordSize);
  std::fseek(file_, static_cast<long>(sizeof(JournalHeader) + first * kJournalRecordSize),
             SEEK_SET);
  if (std::fread(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw InputError(path_, "cannot read the journal back");
  }
  for (size_t i = 0; i < count; ++i) out[i] = DecodeEntry(&bytes[i * kJournalRecordSize]);
  std::fseek(file_, 0, SEEK_END);
}

void BuildJournal::Remove() {
  std::fclose(file_);
  file_ = nullptr;
  std::remove(path_.c_str());
}

}  // namespace handpose::internal
