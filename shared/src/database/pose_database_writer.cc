#include "handpose/database/pose_database_writer.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "handpose/core/checksum.h"
#include "handpose/core/error.h"
#include "handpose/database/cell_index.h"
#include "hdf5_schema.h"
#include "mapped_file.h"

namespace handpose {

using internal::DatasetSpecs;
using internal::H5Handle;
using internal::kNumDatasets;

namespace {

// A failed write: the disk (or quota) is full, or the device failed.
[[noreturn]] void WriteFailed(const std::string& path, const char* what) {
  const int err = errno;
  throw EnvironmentError(
      path, fmt::format("{} failed: {}", what,
                        err == ENOSPC || err == EDQUOT || err == EFBIG ? "the disk is full"
                        : err != 0                                     ? std::strerror(err)
                                   : "write error (disk full?)"));
}

void RefuseIfInUse(const std::string& path) {
  if (internal::FileInUse(path)) {
    throw InputError(
        path,
        "is open in a running program (it holds the database's lock); write the new "
        "database elsewhere and rename it over this one when that program has stopped");
  }
}

}  // namespace

uint64_t DatabaseFileBytes(uint64_t num_entries, const DatabaseHeader& header) {
  uint64_t bytes = 0;
  for (const internal::DatasetSpec& spec : DatasetSpecs()) {
    const uint64_t rows = internal::Rows(spec, num_entries);
    bytes += rows * std::max(1, spec.columns) * internal::ElementSize(spec.type) + 4096;
  }
  constexpr uint64_t kMetadata = 64 << 10;  // groups, attributes, superblock: a generous bound
  return bytes + kMetadata + header.grid_spec.size() + header.rig.size() +
         header.hand_shape.size() + header.feature_params.size();
}

void CheckDatabaseOutput(const std::string& path, uint64_t num_entries,
                         const DatabaseHeader& header, uint64_t extra_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a database file");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  if (!fs::is_directory(parent, ec)) {
    throw InputError(path, fmt::format("the folder {} does not exist", parent.string()));
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw InputError(path, fmt::format("the folder {} is not writable", parent.string()));
  }
  RefuseIfInUse(path);
  struct statvfs fs_info {};
  if (::statvfs(parent.c_str(), &fs_info) == 0) {
    const uint64_t free_bytes = static_cast<uint64_t>(fs_info.f_bavail) * fs_info.f_frsize;
    const uint64_t needed = DatabaseFileBytes(num_entries, header) + extra_bytes;
    if (free_bytes < needed) {
      throw EnvironmentError(parent.string(),
                             fmt::format("the disk is too full: the database needs {:.1f} MB, "
                                         "{:.1f} MB are free",
                                         needed / 1e6, free_bytes / 1e6));
    }
  }
}

struct PoseDatabaseWriter::Handles {
  H5Handle file;
  std::array<H5Handle, kNumDatasets> datasets;
  std::array<Xxh3Stream, kNumDatasets> checksums;
  // What the indexes are built from in Finish().
  std::array<std::vector<std::array<float, kNumProportions>>, 2> proportions;
  std::array<std::vector<uint8_t>, 2> status;
  std::array<std::vector<uint8_t>, 2> cells;  // n x kNumCells

  // Writes rows [first, first + count) of dataset d from `data` (file layout);
  // rows come in order, so the checksum is of the whole dataset in the end.
  void WriteRows(int d, uint64_t first, uint64_t count, const void* data, const std::string& path) {
    if (count == 0) return;
    const internal::DatasetSpec& spec = DatasetSpecs()[d];
    const hsize_t start[2] = {first, 0};
    const hsize_t size[2] = {count, static_cast<hsize_t>(spec.columns)};
    H5Handle file_space(H5Dget_space(datasets[d].get()));
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
    H5Handle mem_space(H5Screate_simple(spec.columns > 0 ? 2 : 1, size, nullptr));
    errno = 0;
    // The host is little-endian (checked at build time), so the file type is the memory type.
    if (H5Dwrite(datasets[d].get(), internal::FileType(spec.type), mem_space.get(),
                 file_space.get(), H5P_DEFAULT, data) < 0) {
      WriteFailed(path, "writing the database");
    }
    checksums[d].Update(data, count * std::max(1, spec.columns) * internal::ElementSize(spec.type));
  }

  // Closes everything; false when the file could not be flushed.
  bool Close() {
    for (auto& d : datasets) d.reset();
    if (!file.valid()) return true;
    errno = 0;
    const herr_t flushed = H5Fflush(file.get(), H5F_SCOPE_GLOBAL);
    const herr_t closed = H5Fclose(file.release());
    return flushed >= 0 && closed >= 0;
  }
};

PoseDatabaseWriter::PoseDatabaseWriter(const std::string& path, const DatabaseHeader& header,
                                       uint64_t num_entries)
    : path_(path), partial_path_(path + ".partial"), num_entries_(num_entries) {
  internal::SilenceHdf5();
  if (num_entries >= (1ull << 32)) {
    throw InputError(path,
                     fmt::format("{} entries: the format holds at most 2^32 - 1", num_entries));
  }
  RefuseIfInUse(path);
  h_ = new Handles;
  try {
    CreateFile(header);
    CreateDatasets();
  } catch (...) {
    Abandon();
    throw;
  }
  for (int cam = 0; cam < 2; ++cam) {
    h_->proportions[cam].reserve(num_entries);
    h_->status[cam].reserve(num_entries);
    h_->cells[cam].reserve(num_entries * kNumCells);
  }
}

void PoseDatabaseWriter::CreateFile(const DatabaseHeader& header) {
  // Metadata with checksums (the 1.10 format) so that a flipped byte in the
  // file's structure is caught on open; objects of 512 bytes and more start on a
  // 4 KiB page so each dataset can be mapped on its own. A strong close: closing
  // the file closes whatever is still open in it, also on an error path.
  H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110);
  H5Pset_alignment(fapl.get(), 512, 4096);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  // No modification times on the root group (nor, below, on any other object), so
  // that the same input gives the same bytes.
  H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), false);
  errno = 0;
  h_->file.reset(H5Fcreate(partial_path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!h_->file.valid()) {
    const int err = errno;
    throw InputError(path_, fmt::format("cannot create '{}': {}", partial_path_,
                                        err != 0 ? std::strerror(err) : "unknown error"));
  }
  const hid_t root = h_->file.get();
  internal::WriteStringAttribute(root, "format", kDatabaseFormatName);
  internal::WriteIntAttribute(root, "format_version", kDatabaseFormatVersion);
  internal::WriteIntAttribute(root, "num_entries", static_cast<long long>(num_entries_));
  std::vector<std::string> names;
  for (const DofInfo& d : DofTable()) names.push_back(d.name);
  internal::WriteStringArrayAttribute(root, "dof_names", names);
  internal::WriteStringAttribute(root, "dof_units", "degrees");
  internal::WriteStringAttribute(root, "grid_spec", header.grid_spec);
  internal::WriteStringAttribute(root, "mesh_digest", header.mesh_digest);
  internal::WriteStringAttribute(root, "hand_shape", header.hand_shape);
  internal::WriteStringAttribute(root, "handedness", header.handedness);
  internal::WriteStringAttribute(root, "rig", header.rig);
  internal::WriteIntAttribute(root, "image_width", header.image_width);
  internal::WriteIntAttribute(root, "image_height", header.image_height);
  internal::WriteStringAttribute(root, "feature_params", header.feature_params);
  internal::WriteStringAttribute(root, "builder_version", header.builder_version);
  internal::WriteStringAttribute(root, "created_utc", header.created_utc);
  if (header.shard) {
    internal::WriteIntAttribute(root, "shard_index", header.shard->index);
    internal::WriteIntAttribute(root, "shard_count", header.shard->count);
    internal::WriteIntAttribute(root, "shard_first_entry",
                                static_cast<long long>(header.shard->first_entry));
    internal::WriteIntAttribute(root, "grid_entries",
                                static_cast<long long>(header.shard->grid_entries));
  }
  internal::WriteIntAttribute(root, "index_bins", kIndexBins);
}

void PoseDatabaseWriter::CreateDatasets() {
  const hid_t root = h_->file.get();
  // Groups and datasets without modification times, so that the same input
  // gives the same bytes.
  H5Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), false);
  const std::pair<const char*, const char*> groups[] = {
      {"/camera0", "camera 0 of the rig"},
      {"/camera1", "camera 1 of the rig"},
      {"/index", "the proportion index of stage 1 of the search, per camera"},
      {"/index/camera0", "camera 0 of the rig"},
      {"/index/camera1", "camera 1 of the rig"},
      {"/cell_index", "lists and a graph for the nearest entries on both cameras' cells"}};
  for (const auto& [name, description] : groups) {
    H5Handle group(H5Gcreate2(root, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
    if (!group.valid()) WriteFailed(partial_path_, "creating a group");
    internal::WriteStringAttribute(group.get(), "description", description);
  }
  H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS);
  H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  H5Pset_obj_track_times(dcpl.get(), false);
  const auto& specs = DatasetSpecs();
  for (int d = 0; d < kNumDatasets; ++d) {
    const hsize_t rows = internal::Rows(specs[d], num_entries_);
    const hsize_t dims[2] = {rows, static_cast<hsize_t>(specs[d].columns)};
    H5Handle space(H5Screate_simple(specs[d].columns > 0 ? 2 : 1, dims, nullptr));
    errno = 0;
    h_->datasets[d].reset(H5Dcreate2(root, specs[d].path.c_str(), internal::FileType(specs[d].type),
                                     space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    if (!h_->datasets[d].valid()) {
      WriteFailed(partial_path_, fmt::format("allocating {} entries", num_entries_).c_str());
    }
    internal::WriteStringAttribute(h_->datasets[d].get(), "description", specs[d].description);
    internal::WriteStringAttribute(h_->datasets[d].get(), "units", specs[d].units);
  }
}

void PoseDatabaseWriter::Abandon() {
  if (h_ == nullptr) return;
  h_->Close();
  delete h_;
  h_ = nullptr;
  std::remove(partial_path_.c_str());
}

PoseDatabaseWriter::~PoseDatabaseWriter() { Abandon(); }

void PoseDatabaseWriter::Append(std::span<const DatabaseEntry> entries) {
  HANDPOSE_CHECK(h_ != nullptr);
  HANDPOSE_CHECK(written_ + entries.size() <= num_entries_);
  if (entries.empty()) return;
  const size_t n = entries.size();
  const auto& specs = DatasetSpecs();
  std::vector<uint8_t> buffer;
  for (int d = 0; d < internal::kIndex0; ++d) {
    const size_t row_bytes = std::max(1, specs[d].columns) * internal::ElementSize(specs[d].type);
    buffer.resize(n * row_bytes);
    for (size_t i = 0; i < n; ++i) {
      const DatabaseEntry& e = entries[i];
      uint8_t* row = buffer.data() + i * row_bytes;
      if (d == internal::kAngles) {
        std::memcpy(row, e.angles.data(), row_bytes);
        continue;
      }
      const int cam = d >= internal::kCamera1 ? 1 : 0;
      const StoredView& v = e.views[cam];
      switch (d - (cam == 0 ? internal::kCamera0 : internal::kCamera1)) {
        case internal::kProportions:
          std::memcpy(row, v.proportions.data(), row_bytes);
          break;
        case internal::kCells:
          std::memcpy(row, v.cells.data(), row_bytes);
          break;
        case internal::kHandArea:
          std::memcpy(row, &v.hand_area, row_bytes);
          break;
        case internal::kStatus:
          std::memcpy(row, &v.status, row_bytes);
          break;
      }
    }
    h_->WriteRows(d, written_, n, buffer.data(), partial_path_);
  }
  for (const DatabaseEntry& e : entries) {
    for (int cam = 0; cam < 2; ++cam) {
      h_->proportions[cam].push_back(e.views[cam].proportions);
      h_->status[cam].push_back(e.views[cam].status);
      h_->cells[cam].insert(h_->cells[cam].end(), e.views[cam].cells.begin(),
                            e.views[cam].cells.end());
    }
  }
  written_ += n;
}

void PoseDatabaseWriter::WriteIndex() {
  // The proportion index: a stable counting sort of the entries by bucket, views
  // without a hand in the extra last bucket.
  for (int cam = 0; cam < 2; ++cam) {
    const int base = cam == 0 ? internal::kIndex0 : internal::kIndex1;
    std::vector<uint32_t> bucket(num_entries_);
    std::vector<uint32_t> start(kIndexBuckets + 2, 0);
    for (uint64_t i = 0; i < num_entries_; ++i) {
      bucket[i] = h_->status[cam][i] == 0 ? IndexBucket(h_->proportions[cam][i]) : kIndexBuckets;
      ++start[bucket[i] + 1];
    }
    for (int b = 0; b <= kIndexBuckets; ++b) start[b + 1] += start[b];
    std::vector<uint32_t> order(num_entries_);
    std::vector<std::array<float, kNumProportions>> sorted(num_entries_);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint64_t i = 0; i < num_entries_; ++i) {
      const uint32_t at = fill[bucket[i]]++;
      order[at] = static_cast<uint32_t>(i);
      sorted[at] = h_->proportions[cam][i];
    }
    h_->WriteRows(base + internal::kOrder, 0, num_entries_, order.data(), partial_path_);
    h_->WriteRows(base + internal::kSortedProportions, 0, num_entries_, sorted.data(),
                  partial_path_);
    h_->WriteRows(base + internal::kBucketStart, 0, start.size(), start.data(), partial_path_);
  }
}

void PoseDatabaseWriter::WriteCellIndex() {
  const CellIndexArrays a =
      BuildCellIndex(h_->cells[0].data(), h_->cells[1].data(), h_->status[0].data(),
                     h_->status[1].data(), num_entries_);
  const auto write = [&](int part, const auto& rows) {
    h_->WriteRows(internal::kCellIndex + part, 0,
                  internal::Rows(DatasetSpecs()[internal::kCellIndex + part], num_entries_),
                  rows.data(), partial_path_);
  };
  write(internal::kCoarse, a.coarse);
  write(internal::kFine, a.fine);
  write(internal::kListStart, a.list_start);
  write(internal::kListEntries, a.list_entries);
  write(internal::kNeighbors, a.neighbors);
}

void PoseDatabaseWriter::Finish() {
  HANDPOSE_CHECK(h_ != nullptr);
  HANDPOSE_CHECK(written_ == num_entries_);
  try {
    WriteIndex();
    WriteCellIndex();
    for (int d = 0; d < kNumDatasets; ++d) {
      internal::WriteStringAttribute(h_->datasets[d].get(), internal::kChecksumAttribute,
                                     ChecksumString(h_->checksums[d].Digest()));
    }
    if (!h_->Close()) WriteFailed(partial_path_, "flushing the database");
    delete h_;
    h_ = nullptr;
    RefuseIfInUse(path_);
    if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
      WriteFailed(path_, "renaming the finished database into place");
    }
  } catch (...) {
    Abandon();
    std::remove(partial_path_.c_str());
    throw;
  }
}

}  // namespace handpose
