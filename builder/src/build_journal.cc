#include "build_journal.h"

#include <fmt/format.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "handpose/core/checksum.h"
#include "handpose/core/error.h"

namespace handpose::internal {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'J', 'O', 'U', 'R', 'N', '2'};
struct JournalHeader {
  char magic[8];
  uint64_t digest;
  uint64_t num_entries;
  uint64_t block_size;
};
static_assert(sizeof(JournalHeader) == kJournalHeaderSize);

[[noreturn]] void WriteFailed(const std::string& path) {
  const int err = errno;
  throw EnvironmentError(
      path, fmt::format("cannot write the build journal: {}",
                        err == ENOSPC || err == EDQUOT || err == EFBIG ? "the disk is full"
                                                                       : std::strerror(err)));
}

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

uint64_t BuildJournal::Bytes(uint64_t num_entries, int block_size) {
  const uint64_t blocks = (num_entries + block_size - 1) / block_size;
  return kJournalHeaderSize + num_entries * kJournalRecordSize + blocks * kJournalChecksumSize;
}

uint64_t BuildJournal::BlockOffset(uint64_t first_entry) const {
  // first_entry is a block boundary or the end, after a last block that may be short.
  const uint64_t blocks_before = (first_entry + block_size_ - 1) / block_size_;
  return kJournalHeaderSize + first_entry * kJournalRecordSize +
         blocks_before * kJournalChecksumSize;
}

size_t BuildJournal::BlockEntries(uint64_t first_entry) const {
  return static_cast<size_t>(std::min(block_size_, num_entries_ - first_entry));
}

BuildJournal::BuildJournal(const std::string& path, uint64_t digest, uint64_t num_entries,
                           int block_size, bool resume)
    : path_(path), num_entries_(num_entries), block_size_(static_cast<uint64_t>(block_size)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists && !resume) {
    throw InputError(path,
                     "an interrupted build left this journal: pass --resume to continue "
                     "it, or delete it to start over");
  }
  if (!exists) {
    file_ = std::fopen(path.c_str(), "w+b");
    if (file_ == nullptr) {
      throw InputError(path, fmt::format("cannot create: {}", std::strerror(errno)));
    }
    JournalHeader header = {{}, digest, num_entries, block_size_};
    std::memcpy(header.magic, kMagic, 8);
    if (std::fwrite(&header, sizeof header, 1, file_) != 1 || std::fflush(file_) != 0) {
      WriteFailed(path);
    }
    return;
  }
  file_ = std::fopen(path.c_str(), "r+b");
  if (file_ == nullptr)
    throw InputError(path, fmt::format("cannot open: {}", std::strerror(errno)));
  JournalHeader have{};
  if (std::fread(&have, sizeof have, 1, file_) != 1 || std::memcmp(have.magic, kMagic, 8) != 0) {
    throw InputError(path, "not a build journal of this version; delete it to start over");
  }
  if (have.digest != digest || have.num_entries != num_entries || have.block_size != block_size_) {
    throw InputError(path,
                     "this journal is of another build (grid, mesh, rig, shape, shard or "
                     "version differ); delete it to start over");
  }
  // Keep the blocks up to the first incomplete or damaged one.
  std::vector<uint8_t> bytes;
  while (completed_ < num_entries_) {
    const size_t n = BlockEntries(completed_);
    bytes.resize(n * kJournalRecordSize + kJournalChecksumSize);
    if (std::fread(bytes.data(), 1, bytes.size(), file_) != bytes.size()) break;  // incomplete
    uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + n * kJournalRecordSize, sizeof stored);
    if (stored != Xxh3(bytes.data(), n * kJournalRecordSize)) {
      damaged_from_ = static_cast<int64_t>(completed_);
      break;
    }
    completed_ += n;
  }
  TruncateAt(completed_);
}

BuildJournal::~BuildJournal() {
  if (file_ != nullptr) std::fclose(file_);
}

void BuildJournal::TruncateAt(uint64_t first_entry) {
  std::fflush(file_);
  std::error_code ec;
  std::filesystem::resize_file(path_, BlockOffset(first_entry), ec);
  if (ec) throw EnvironmentError(path_, "cannot truncate the journal: " + ec.message());
  std::fseek(file_, 0, SEEK_END);
  completed_ = first_entry;
}

void BuildJournal::Append(const DatabaseEntry* entries, size_t count) {
  HANDPOSE_CHECK(count == BlockEntries(completed_));
  std::vector<uint8_t> bytes(count * kJournalRecordSize + kJournalChecksumSize);
  for (size_t i = 0; i < count; ++i) EncodeEntry(entries[i], &bytes[i * kJournalRecordSize]);
  const uint64_t sum = Xxh3(bytes.data(), count * kJournalRecordSize);
  std::memcpy(bytes.data() + count * kJournalRecordSize, &sum, sizeof sum);
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() ||
      std::fflush(file_) != 0) {
    WriteFailed(path_);
  }
  completed_ += count;
}

void BuildJournal::Read(uint64_t first, size_t count, DatabaseEntry* out) {
  HANDPOSE_CHECK(first % block_size_ == 0 && first + count <= completed_);
  std::fseek(file_, static_cast<long>(BlockOffset(first)), SEEK_SET);
  std::vector<uint8_t> bytes;
  for (size_t done = 0; done < count;) {
    const uint64_t at = first + done;
    const size_t n = BlockEntries(at);
    HANDPOSE_CHECK(done + n <= count);
    bytes.resize(n * kJournalRecordSize + kJournalChecksumSize);
    uint64_t stored = 0;
    if (std::fread(bytes.data(), 1, bytes.size(), file_) != bytes.size() ||
        (std::memcpy(&stored, bytes.data() + n * kJournalRecordSize, sizeof stored),
         stored != Xxh3(bytes.data(), n * kJournalRecordSize))) {
      TruncateAt(at);
      throw InputError(path_, fmt::format("the block of entries {}-{} is damaged and was cut "
                                          "from the journal: run the same command with --resume "
                                          "to render it again",
                                          at, at + n - 1));
    }
    for (size_t i = 0; i < n; ++i) out[done + i] = DecodeEntry(&bytes[i * kJournalRecordSize]);
    done += n;
  }
  std::fseek(file_, 0, SEEK_END);
}

void BuildJournal::Remove() {
  std::fclose(file_);
  file_ = nullptr;
  std::remove(path_.c_str());
}

}  // namespace handpose::internal
