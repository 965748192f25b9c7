#include "handpose/database/pose_database_writer.h"

#include <fmt/format.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>

#include "handpose/core/error.h"
#include "hdf5_schema.h"

namespace handpose {

using internal::DatasetSpecs;
using internal::H5Handle;

struct PoseDatabaseWriter::Handles {
  H5Handle file;
  std::array<H5Handle, internal::kNumDatasets> datasets;
};

PoseDatabaseWriter::PoseDatabaseWriter(const std::string& path, const DatabaseHeader& header,
                                       uint64_t num_entries)
    : path_(path), partial_path_(path + ".partial"), num_entries_(num_entries) {
  internal::SilenceHdf5();
  // Metadata with checksums (the 1.10 format) so that a flipped byte in the
  // file's structure is caught on open; objects of 512 bytes and more start on a
  // 4 KiB page so each dataset can be mapped on its own.
  H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110);
  H5Pset_alignment(fapl.get(), 512, 4096);
  h_ = new Handles;
  // No modification times on the root group (nor, below, on any other object), so
  // that the same input gives the same bytes.
  H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), false);
  h_->file.reset(H5Fcreate(partial_path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!h_->file.valid()) {
    delete h_;
    h_ = nullptr;
    throw InputError(path, fmt::format("cannot create '{}' (does the folder exist, is it "
                                       "writable?)",
                                       partial_path_));
  }
  const hid_t root = h_->file.get();
  internal::WriteStringAttribute(root, "format", kDatabaseFormatName);
  internal::WriteIntAttribute(root, "format_version", kDatabaseFormatVersion);
  internal::WriteIntAttribute(root, "num_entries", static_cast<long long>(num_entries));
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

  // Groups and datasets without modification times, so that the same input
  // gives the same bytes.
  H5Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), false);
  for (const char* g : {"/camera0", "/camera1"}) {
    H5Handle group(H5Gcreate2(root, g, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
    HANDPOSE_CHECK(group.valid());
    internal::WriteStringAttribute(group.get(), "camera",
                                   g[7] == '0' ? "camera 0 of the rig" : "camera 1 of the rig");
  }
  H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS);
  H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  H5Pset_obj_track_times(dcpl.get(), false);
  const auto& specs = DatasetSpecs();
  for (int d = 0; d < internal::kNumDatasets; ++d) {
    const hsize_t dims[2] = {num_entries, static_cast<hsize_t>(specs[d].columns)};
    H5Handle space(H5Screate_simple(specs[d].columns > 0 ? 2 : 1, dims, nullptr));
    h_->datasets[d].reset(H5Dcreate2(root, specs[d].path.c_str(), internal::FileType(specs[d].type),
                                     space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    if (!h_->datasets[d].valid()) {
      delete h_;
      h_ = nullptr;
      std::remove(partial_path_.c_str());
      throw InputError(path, fmt::format("cannot allocate {} entries (disk full?)", num_entries));
    }
    internal::WriteStringAttribute(h_->datasets[d].get(), "description", specs[d].description);
    internal::WriteStringAttribute(h_->datasets[d].get(), "units", specs[d].units);
  }
}

PoseDatabaseWriter::~PoseDatabaseWriter() {
  if (h_ != nullptr) {
    delete h_;
    std::remove(partial_path_.c_str());
  }
}

void PoseDatabaseWriter::Append(std::span<const DatabaseEntry> entries) {
  HANDPOSE_CHECK(h_ != nullptr);
  HANDPOSE_CHECK(written_ + entries.size() <= num_entries_);
  if (entries.empty()) return;
  const size_t n = entries.size();
  const auto& specs = DatasetSpecs();
  std::vector<uint8_t> buffer;
  for (int d = 0; d < internal::kNumDatasets; ++d) {
    const int cols = std::max(1, specs[d].columns);
    const size_t elem = internal::ElementSize(specs[d].type);
    buffer.resize(n * cols * elem);
    for (size_t i = 0; i < n; ++i) {
      const DatabaseEntry& e = entries[i];
      uint8_t* row = buffer.data() + i * cols * elem;
      if (d == internal::kAngles) {
        std::memcpy(row, e.angles.data(), cols * elem);
        continue;
      }
      const int cam = d >= internal::kCamera1 ? 1 : 0;
      const StoredView& v = e.views[cam];
      switch (d - (cam == 0 ? internal::kCamera0 : internal::kCamera1)) {
        case internal::kProportions:
          std::memcpy(row, v.proportions.data(), cols * elem);
          break;
        case internal::kCells:
          std::memcpy(row, v.cells.data(), cols * elem);
          break;
        case internal::kHandArea:
          std::memcpy(row, &v.hand_area, elem);
          break;
        case internal::kStatus:
          std::memcpy(row, &v.status, elem);
          break;
      }
    }
    const hsize_t start[2] = {written_, 0};
    const hsize_t count[2] = {n, static_cast<hsize_t>(specs[d].columns)};
    const int rank = specs[d].columns > 0 ? 2 : 1;
    H5Handle file_space(H5Dget_space(h_->datasets[d].get()));
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    H5Handle mem_space(H5Screate_simple(rank, count, nullptr));
    // The host is little-endian (checked at build time), so the file type is the memory type.
    if (H5Dwrite(h_->datasets[d].get(), internal::FileType(specs[d].type), mem_space.get(),
                 file_space.get(), H5P_DEFAULT, buffer.data()) < 0) {
      throw InputError(partial_path_, "write failed (disk full?)");
    }
  }
  written_ += n;
}

void PoseDatabaseWriter::Finish() {
  HANDPOSE_CHECK(h_ != nullptr);
  HANDPOSE_CHECK(written_ == num_entries_);
  for (auto& d : h_->datasets) d.reset();
  const herr_t flushed = H5Fflush(h_->file.get(), H5F_SCOPE_GLOBAL);
  const herr_t closed = H5Fclose(h_->file.release());
  delete h_;
  h_ = nullptr;
  if (flushed < 0 || closed < 0) {
    std::remove(partial_path_.c_str());
    throw InputError(partial_path_, "could not flush the database (disk full?)");
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(partial_path_.c_str());
    throw InputError(path_, fmt::format("cannot rename the finished database into place: {}",
                                        std::strerror(err)));
  }
}

}  // namespace handpose
