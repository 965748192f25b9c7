#include "handpose/database/pose_database.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "handpose/core/error.h"
#include "hdf5_schema.h"

namespace handpose {

static_assert(std::endian::native == std::endian::little,
              "the database stores little-endian data and maps it as is");

using internal::DatasetSpecs;
using internal::H5Handle;

// Memory for a dataset read in (Access::kRead): 2 MiB aligned and marked for
// transparent huge pages, since the search reads the cells at random and 4 KiB
// pages would make nearly every access a TLB miss.
struct HugeBuffer {
  void* data = nullptr;
  size_t size = 0;
  void Allocate(size_t bytes) {
    constexpr size_t kHuge = 2u << 20;
    size = (bytes + kHuge - 1) / kHuge * kHuge;
    data = size > 0 ? std::aligned_alloc(kHuge, size) : nullptr;
    if (data != nullptr) madvise(data, size, MADV_HUGEPAGE);
  }
  ~HugeBuffer() { std::free(data); }
};

struct PoseDatabase::Storage {
  void* map = nullptr;
  size_t map_size = 0;
  std::array<HugeBuffer, internal::kNumDatasets> buffers;  // kRead
  ~Storage() {
    if (map != nullptr) munmap(map, map_size);
  }
};

PoseDatabase::PoseDatabase(PoseDatabase&&) noexcept = default;
PoseDatabase& PoseDatabase::operator=(PoseDatabase&&) noexcept = default;
PoseDatabase::~PoseDatabase() = default;

namespace {

struct DatasetLocation {
  haddr_t offset = 0;
  size_t bytes = 0;
};

std::string RequireString(hid_t root, const char* name, const std::string& path) {
  std::string value;
  if (!internal::ReadStringAttribute(root, name, &value)) {
    throw InputError(path, fmt::format("root attribute '{}' is missing or not a string", name));
  }
  return value;
}

long long RequireInt(hid_t root, const char* name, const std::string& path) {
  long long value = 0;
  if (!internal::ReadIntAttribute(root, name, &value)) {
    throw InputError(path, fmt::format("root attribute '{}' is missing or not an integer", name));
  }
  return value;
}

// Checks one dataset against the schema and returns where its bytes are.
DatasetLocation CheckDataset(hid_t file, const internal::DatasetSpec& spec, uint64_t entries,
                             uint64_t file_size, const std::string& path) {
  const uint64_t n = spec.per_bucket ? kIndexBuckets + 2 : entries;
  // H5Lexists needs every parent group to exist, so test the path prefix by prefix.
  for (size_t slash = spec.path.find('/', 1);; slash = spec.path.find('/', slash + 1)) {
    const std::string prefix = spec.path.substr(0, slash);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      throw InputError(path, fmt::format("dataset {} is missing", spec.path));
    }
    if (slash == std::string::npos) break;
  }
  H5Handle ds(H5Dopen2(file, spec.path.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw InputError(path, fmt::format("dataset {} cannot be opened", spec.path));
  H5Handle type(H5Dget_type(ds.get()));
  if (H5Tequal(type.get(), internal::FileType(spec.type)) <= 0) {
    throw InputError(path, fmt::format("dataset {} has the wrong element type", spec.path));
  }
  H5Handle space(H5Dget_space(ds.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  const int want_rank = spec.columns > 0 ? 2 : 1;
  if (rank != want_rank || H5Sget_simple_extent_dims(space.get(), dims, nullptr) != rank ||
      dims[0] != n || (rank == 2 && dims[1] != static_cast<hsize_t>(spec.columns))) {
    throw InputError(path, fmt::format("dataset {} has shape [{}{}], expected [{}{}]", spec.path,
                                       dims[0], rank == 2 ? fmt::format(", {}", dims[1]) : "", n,
                                       spec.columns > 0 ? fmt::format(", {}", spec.columns) : ""));
  }
  H5Handle dcpl(H5Dget_create_plist(ds.get()));
  if (H5Pget_nfilters(dcpl.get()) != 0) {
    throw InputError(path, fmt::format("dataset {} is compressed or filtered; the format stores "
                                       "raw data only",
                                       spec.path));
  }
  if (H5Pget_layout(dcpl.get()) != H5D_CONTIGUOUS) {
    throw InputError(path, fmt::format("dataset {} is not contiguous (chunked or compact); "
                                       "it cannot be mapped",
                                       spec.path));
  }
  DatasetLocation loc;
  loc.bytes = static_cast<size_t>(n) * std::max(1, spec.columns) * internal::ElementSize(spec.type);
  loc.offset = H5Dget_offset(ds.get());
  if (n > 0 && (loc.offset == HADDR_UNDEF || H5Dget_storage_size(ds.get()) != loc.bytes)) {
    throw InputError(path, fmt::format("dataset {} has no storage allocated", spec.path));
  }
  if (n > 0 && (loc.offset > file_size || loc.bytes > file_size - loc.offset)) {
    throw InputError(
        path, fmt::format("dataset {} lies beyond the end of the file (truncated?)", spec.path));
  }
  return loc;
}

}  // namespace

PoseDatabase PoseDatabase::Open(const std::string& path, Access access) {
  internal::SilenceHdf5();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "no such database file");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "not a regular file");
  const uint64_t file_size = static_cast<uint64_t>(st.st_size);
  {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw InputError(path, fmt::format("cannot read: {}", std::strerror(errno)));
    ::close(fd);
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "not an HDF5 file");
  H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw InputError(path, "corrupt or truncated HDF5 file (cannot open it)");
  const hid_t root = file.get();

  std::string format;
  if (!internal::ReadStringAttribute(root, "format", &format) || format != kDatabaseFormatName) {
    throw InputError(path, fmt::format("not a hand pose database (format attribute '{}', "
                                       "expected '{}')",
                                       format, kDatabaseFormatName));
  }
  const long long version = RequireInt(root, "format_version", path);
  if (version != kDatabaseFormatVersion) {
    throw InputError(path, fmt::format("database format version {}, this program reads version "
                                       "{}; rebuild the database",
                                       version, kDatabaseFormatVersion));
  }
  const long long n = RequireInt(root, "num_entries", path);
  if (n < 0) throw InputError(path, "negative num_entries");

  PoseDatabase db;
  db.path_ = path;
  db.size_ = static_cast<uint64_t>(n);
  DatabaseHeader& h = db.header_;
  h.grid_spec = RequireString(root, "grid_spec", path);
  h.mesh_digest = RequireString(root, "mesh_digest", path);
  h.hand_shape = RequireString(root, "hand_shape", path);
  h.handedness = RequireString(root, "handedness", path);
  h.rig = RequireString(root, "rig", path);
  h.image_width = static_cast<int>(RequireInt(root, "image_width", path));
  h.image_height = static_cast<int>(RequireInt(root, "image_height", path));
  h.feature_params = RequireString(root, "feature_params", path);
  h.builder_version = RequireString(root, "builder_version", path);
  h.created_utc = RequireString(root, "created_utc", path);
  if (H5Aexists(root, "shard_index") > 0) {
    ShardInfo shard;
    shard.index = static_cast<int>(RequireInt(root, "shard_index", path));
    shard.count = static_cast<int>(RequireInt(root, "shard_count", path));
    shard.first_entry = static_cast<uint64_t>(RequireInt(root, "shard_first_entry", path));
    shard.grid_entries = static_cast<uint64_t>(RequireInt(root, "grid_entries", path));
    if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count ||
        shard.first_entry + db.size_ > shard.grid_entries) {
      throw InputError(path, "inconsistent shard attributes");
    }
    h.shard = shard;
  }

  if (RequireInt(root, "index_bins", path) != kIndexBins) {
    throw InputError(path, fmt::format("proportion index of {} bins, this program reads {}",
                                       RequireInt(root, "index_bins", path), kIndexBins));
  }
  const auto& specs = DatasetSpecs();
  std::array<DatasetLocation, internal::kNumDatasets> loc;
  for (int d = 0; d < internal::kNumDatasets; ++d) {
    loc[d] = CheckDataset(root, specs[d], db.size_, file_size, path);
  }

  db.storage_ = std::make_unique<Storage>();
  std::array<const uint8_t*, internal::kNumDatasets> data{};
  if (access != Access::kRead && file_size > 0) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    void* map = fd >= 0 ? mmap(nullptr, file_size, PROT_READ, MAP_SHARED, fd, 0) : MAP_FAILED;
    if (fd >= 0) ::close(fd);
    if (map != MAP_FAILED) {
      db.storage_->map = map;
      db.storage_->map_size = file_size;
      db.mapped_ = true;
      for (int d = 0; d < internal::kNumDatasets; ++d) {
        data[d] = static_cast<const uint8_t*>(map) + loc[d].offset;
      }
    } else if (access == Access::kMap) {
      throw InputError(path, fmt::format("cannot memory-map: {}", std::strerror(errno)));
    }
  }
  if (!db.mapped_) {
    for (int d = 0; d < internal::kNumDatasets; ++d) {
      HugeBuffer& buffer = db.storage_->buffers[d];
      if (loc[d].bytes == 0) continue;
      buffer.Allocate(loc[d].bytes);
      if (buffer.data == nullptr) throw InputError(path, "out of memory reading the database");
      H5Handle ds(H5Dopen2(root, specs[d].path.c_str(), H5P_DEFAULT));
      if (H5Dread(ds.get(), internal::FileType(specs[d].type), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                  buffer.data) < 0) {
        throw InputError(path, fmt::format("cannot read dataset {}", specs[d].path));
      }
      data[d] = static_cast<const uint8_t*>(buffer.data);
    }
  }
  db.angles_ = reinterpret_cast<const float*>(data[internal::kAngles]);
  for (int cam = 0; cam < 2; ++cam) {
    const int base = cam == 0 ? internal::kCamera0 : internal::kCamera1;
    db.proportions_[cam] = reinterpret_cast<const float*>(data[base + internal::kProportions]);
    db.cells_[cam] = data[base + internal::kCells];
    db.area_[cam] = reinterpret_cast<const uint32_t*>(data[base + internal::kHandArea]);
    db.status_[cam] = data[base + internal::kStatus];
    const int ibase = cam == 0 ? internal::kIndex0 : internal::kIndex1;
    ProportionIndex& index = db.index_[cam];
    index.order = reinterpret_cast<const uint32_t*>(data[ibase + internal::kOrder]);
    index.sorted_proportions =
        reinterpret_cast<const float*>(data[ibase + internal::kSortedProportions]);
    index.bucket_start = reinterpret_cast<const uint32_t*>(data[ibase + internal::kBucketStart]);
    // The search trusts these as array positions: check them (a few ms for 770k).
    uint32_t previous = 0;
    for (int b = 0; b < kIndexBuckets + 2; ++b) {
      if (index.bucket_start[b] < previous || index.bucket_start[b] > db.size_) {
        throw InputError(path, fmt::format("camera {} index: bucket_start is corrupt", cam));
      }
      previous = index.bucket_start[b];
    }
    if (previous != db.size_ || index.bucket_start[0] != 0) {
      throw InputError(path, fmt::format("camera {} index does not cover the entries", cam));
    }
    uint32_t worst = 0;
    for (uint64_t i = 0; i < db.size_; ++i) worst = std::max(worst, index.order[i]);
    if (db.size_ > 0 && worst >= db.size_) {
      throw InputError(path, fmt::format("camera {} index: order is corrupt", cam));
    }
  }
  return db;
}

HandPose PoseDatabase::Pose(uint64_t i) const {
  HANDPOSE_CHECK(i < size_);
  HandPose pose;
  for (int d = 0; d < kNumDofs; ++d) pose.deg[d] = angles_[i * kNumDofs + d];
  return pose;
}

DatabaseEntry PoseDatabase::Entry(uint64_t i) const {
  HANDPOSE_CHECK(i < size_);
  DatabaseEntry e;
  std::memcpy(e.angles.data(), angles_ + i * kNumDofs, sizeof(float) * kNumDofs);
  for (int cam = 0; cam < 2; ++cam) {
    StoredView& v = e.views[cam];
    std::memcpy(v.proportions.data(), proportions_[cam] + i * kNumProportions,
                sizeof(float) * kNumProportions);
    std::memcpy(v.cells.data(), cells_[cam] + i * kNumCells, kNumCells);
    v.hand_area = area_[cam][i];
    v.status = status_[cam][i];
  }
  return e;
}

}  // namespace handpose
