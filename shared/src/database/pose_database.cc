#include "handpose/database/pose_database.h"

#include <sys/mman.h>
#include <sys/stat.h>

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "handpose/core/checksum.h"
#include "handpose/core/error.h"
#include "hdf5_schema.h"
#include "mapped_file.h"

namespace handpose {

static_assert(std::endian::native == std::endian::little,
              "the database stores little-endian data and maps it as is");

using internal::DatasetSpecs;
using internal::H5Handle;
using internal::kNumDatasets;

namespace {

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

// Where one dataset's bytes are in the file, and their stored checksum.
struct DatasetLocation {
  haddr_t offset = 0;
  size_t bytes = 0;
  uint64_t checksum = 0;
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

// The format, version and root attributes; returns the number of entries.
uint64_t ReadHeader(hid_t root, const std::string& path, DatabaseHeader* h) {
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
  if (n < 0 || n >= (1ll << 32)) throw InputError(path, fmt::format("num_entries {}", n));
  h->grid_spec = RequireString(root, "grid_spec", path);
  h->mesh_digest = RequireString(root, "mesh_digest", path);
  h->hand_shape = RequireString(root, "hand_shape", path);
  h->handedness = RequireString(root, "handedness", path);
  h->rig = RequireString(root, "rig", path);
  const long long width = RequireInt(root, "image_width", path);
  const long long height = RequireInt(root, "image_height", path);
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw InputError(path, fmt::format("image size {}x{} is out of range", width, height));
  }
  h->image_width = static_cast<int>(width);
  h->image_height = static_cast<int>(height);
  h->feature_params = RequireString(root, "feature_params", path);
  h->builder_version = RequireString(root, "builder_version", path);
  h->created_utc = RequireString(root, "created_utc", path);
  if (H5Aexists(root, "shard_index") > 0) {
    const long long index = RequireInt(root, "shard_index", path);
    const long long count = RequireInt(root, "shard_count", path);
    const long long first = RequireInt(root, "shard_first_entry", path);
    const long long grid = RequireInt(root, "grid_entries", path);
    if (count < 1 || count > 1000000 || index < 0 || index >= count || first < 0 || grid < 0 ||
        first > grid || n > grid - first) {
      throw InputError(path, "inconsistent shard attributes");
    }
    h->shard = ShardInfo{static_cast<int>(index), static_cast<int>(count),
                         static_cast<uint64_t>(first), static_cast<uint64_t>(grid)};
  }
  if (const long long bins = RequireInt(root, "index_bins", path); bins != kIndexBins) {
    throw InputError(
        path, fmt::format("proportion index of {} bins, this program reads {}", bins, kIndexBins));
  }
  return static_cast<uint64_t>(n);
}

void RequireDatasetExists(hid_t file, const std::string& name, const std::string& path) {
  // H5Lexists needs every parent group to exist, so test the path prefix by prefix.
  for (size_t slash = name.find('/', 1);; slash = name.find('/', slash + 1)) {
    if (H5Lexists(file, name.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) {
      throw InputError(path, fmt::format("dataset {} is missing", name));
    }
    if (slash == std::string::npos) return;
  }
}

uint64_t ReadChecksum(hid_t ds, const std::string& name, const std::string& path) {
  std::string text;
  uint64_t value = 0;
  char tail = 0;
  if (!internal::ReadStringAttribute(ds, internal::kChecksumAttribute, &text) ||
      std::sscanf(text.c_str(), "xxh3_64:%16lx%c", &value, &tail) != 1 ||
      ChecksumString(value) != text) {
    throw InputError(path, fmt::format("dataset {} has no readable checksum attribute", name));
  }
  return value;
}

// Checks one dataset against the schema and returns where its bytes are.
DatasetLocation CheckDataset(hid_t file, const internal::DatasetSpec& spec, uint64_t entries,
                             uint64_t file_size, const std::string& path) {
  const uint64_t n = internal::Rows(spec, entries);
  RequireDatasetExists(file, spec.path, path);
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
  loc.checksum = ReadChecksum(ds.get(), spec.path, path);
  return loc;
}

}  // namespace

struct PoseDatabase::Storage {
  std::unique_ptr<internal::MappedFile> file;
  std::array<HugeBuffer, kNumDatasets> buffers;  // Access::kRead
  std::array<const uint8_t*, kNumDatasets> data{};
  std::array<DatasetLocation, kNumDatasets> location;
};

PoseDatabase::PoseDatabase(PoseDatabase&&) noexcept = default;
PoseDatabase& PoseDatabase::operator=(PoseDatabase&&) noexcept = default;
PoseDatabase::~PoseDatabase() = default;

PoseDatabase PoseDatabase::Open(const std::string& path, Access access, Content content) {
  internal::SilenceHdf5();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "no such database file");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "not a regular file");
  PoseDatabase db;
  db.path_ = path;
  db.storage_ = std::make_unique<Storage>();
  Storage& s = *db.storage_;
  s.file = std::make_unique<internal::MappedFile>(path);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "not an HDF5 file");
  H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw InputError(path, "corrupt or truncated HDF5 file (cannot open it)");
  db.size_ = ReadHeader(file.get(), path, &db.header_);
  for (int d = 0; d < kNumDatasets; ++d) {
    s.location[d] = CheckDataset(file.get(), DatasetSpecs()[d], db.size_, s.file->size(), path);
  }
  if (access != Access::kRead && s.file->Map()) {
    db.mapped_ = true;
    for (int d = 0; d < kNumDatasets; ++d) s.data[d] = s.file->data() + s.location[d].offset;
  } else if (access == Access::kMap) {
    throw InputError(path, fmt::format("cannot memory-map: {}", std::strerror(errno)));
  } else {
    for (int d = 0; d < kNumDatasets; ++d) {
      HugeBuffer& buffer = s.buffers[d];
      if (s.location[d].bytes == 0) continue;
      buffer.Allocate(s.location[d].bytes);
      if (buffer.data == nullptr)
        throw EnvironmentError(path, "out of memory reading the database");
      H5Handle ds(H5Dopen2(file.get(), DatasetSpecs()[d].path.c_str(), H5P_DEFAULT));
      if (H5Dread(ds.get(), internal::FileType(DatasetSpecs()[d].type), H5S_ALL, H5S_ALL,
                  H5P_DEFAULT, buffer.data) < 0) {
        throw InputError(path, fmt::format("cannot read dataset {}", DatasetSpecs()[d].path));
      }
      s.data[d] = static_cast<const uint8_t*>(buffer.data);
    }
  }
  db.PointAtDatasets();
  db.CheckIndexBounds();
  if (content == Content::kCheck) db.CheckContent();
  return db;
}

void PoseDatabase::PointAtDatasets() {
  const auto& data = storage_->data;
  angles_ = reinterpret_cast<const float*>(data[internal::kAngles]);
  for (int cam = 0; cam < 2; ++cam) {
    const int base = cam == 0 ? internal::kCamera0 : internal::kCamera1;
    proportions_[cam] = reinterpret_cast<const float*>(data[base + internal::kProportions]);
    cells_[cam] = data[base + internal::kCells];
    area_[cam] = reinterpret_cast<const uint32_t*>(data[base + internal::kHandArea]);
    status_[cam] = data[base + internal::kStatus];
    const int ibase = cam == 0 ? internal::kIndex0 : internal::kIndex1;
    ProportionIndex& index = index_[cam];
    index.order = reinterpret_cast<const uint32_t*>(data[ibase + internal::kOrder]);
    index.sorted_proportions =
        reinterpret_cast<const float*>(data[ibase + internal::kSortedProportions]);
    index.bucket_start = reinterpret_cast<const uint32_t*>(data[ibase + internal::kBucketStart]);
  }
  const auto u32 = [&](int part) {
    return reinterpret_cast<const uint32_t*>(data[internal::kCellIndex + part]);
  };
  cell_index_ = {data[internal::kCellIndex + internal::kCoarse],
                 data[internal::kCellIndex + internal::kFine], u32(internal::kListStart),
                 u32(internal::kListEntries), u32(internal::kNeighbors)};
}

// The search trusts these as array positions, from the first query on, so they
// are checked at open whatever Content says (a few ms for 771k entries).
void PoseDatabase::CheckIndexBounds() const {
  for (int cam = 0; cam < 2; ++cam) {
    const ProportionIndex& index = index_[cam];
    CheckStarts(index.bucket_start, kIndexBuckets + 2,
                fmt::format("camera {} index: bucket_start is corrupt", cam),
                fmt::format("camera {} index does not cover the entries", cam));
    CheckEntryNumbers(index.order, size_, fmt::format("camera {} index: order is corrupt", cam));
  }
  // The cell index's lists likewise; its graph (32 numbers an entry, too many
  // to read at every open) is checked by CheckContent, and the search skips a
  // number out of range, so that a damaged graph cannot read outside the file.
  CheckStarts(cell_index_.list_start, kCellLists + 2, "cell index: list_start is corrupt",
              "cell index: the lists do not cover the entries");
  CheckEntryNumbers(cell_index_.list_entries, size_, "cell index: list_entries is corrupt");
}

void PoseDatabase::CheckStarts(const uint32_t* starts, int count, const std::string& corrupt,
                               const std::string& uncovered) const {
  uint32_t previous = 0;
  for (int i = 0; i < count; ++i) {
    if (starts[i] < previous || starts[i] > size_) throw InputError(path_, corrupt);
    previous = starts[i];
  }
  if (previous != size_ || starts[0] != 0) throw InputError(path_, uncovered);
}

void PoseDatabase::CheckEntryNumbers(const uint32_t* values, uint64_t count,
                                     const std::string& corrupt) const {
  uint32_t worst = 0;
  for (uint64_t i = 0; i < count; ++i) worst = std::max(worst, values[i]);
  if (count > 0 && worst >= size_) throw InputError(path_, corrupt);
}

// Collects problems up to a limit; Full() stops the scans early.
struct PoseDatabase::Problems {
  size_t max;
  std::vector<std::string> lines;
  bool Full() const { return lines.size() >= max; }
  template <typename... Args>
  void Add(fmt::format_string<Args...> f, Args&&... args) {
    if (!Full()) lines.push_back(fmt::format(f, std::forward<Args>(args)...));
  }
};

namespace {

// One (entry, proportions) pair as a 64-bit value whose sum over a set does
// not depend on the order: the index's rows and the entries must give the
// same sum, read in sequence on both sides (no random access).
uint64_t PairMix(uint32_t entry, const float* proportions) {
  uint32_t bits[kNumProportions];
  std::memcpy(bits, proportions, sizeof bits);
  uint64_t x = entry;
  for (uint32_t b : bits) x = x * 0x9E3779B97F4A7C15ull + b;
  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<std::string> PoseDatabase::ContentProblems(size_t max_problems) const {
  Problems p{std::max<size_t>(1, max_problems), {}};
  const Storage& s = *storage_;
  for (int d = 0; d < kNumDatasets; ++d) {
    const uint64_t sum = Xxh3(s.data[d], s.location[d].bytes);
    if (sum != s.location[d].checksum) {
      p.Add("dataset {}: checksum {} differs from the stored {} (the data is damaged)",
            DatasetSpecs()[d].path, ChecksumString(sum), ChecksumString(s.location[d].checksum));
    }
  }
  CheckAngles(&p);
  for (int cam = 0; cam < 2; ++cam) {
    CheckViews(cam, &p);
    CheckIndexContent(cam, &p);
  }
  CheckCellIndexContent(&p);
  return p.lines;
}

// Scans without branching on the values (a NaN fails every comparison) and
// looks closer only at entries that fail: a few ms for 771k entries.
void PoseDatabase::CheckAngles(Problems* p) const {
  std::array<float, kNumDofs> lo, hi;
  for (int d = 0; d < kNumDofs; ++d) {
    // Stored as float: allow the rounding of a range end.
    lo[d] = static_cast<float>(DofTable()[d].min_deg - 1e-3);
    hi[d] = static_cast<float>(DofTable()[d].max_deg + 1e-3);
  }
  for (uint64_t i = 0; i < size_ && !p->Full(); ++i) {
    const float* a = angles_ + i * kNumDofs;
    bool ok = true;
    for (int d = 0; d < kNumDofs; ++d) ok &= a[d] >= lo[d] && a[d] <= hi[d];
    if (ok) continue;
    for (int d = 0; d < kNumDofs; ++d) {
      if (a[d] >= lo[d] && a[d] <= hi[d]) continue;
      const DofInfo& info = DofTable()[d];
      p->Add("dataset /angles entry {}: {} = {} is outside its range [{}, {}]", i, info.name, a[d],
             info.min_deg, info.max_deg);
    }
  }
}

void PoseDatabase::CheckViews(int cam, Problems* p) const {
  const uint64_t pixels = static_cast<uint64_t>(header_.image_width) * header_.image_height;
  const auto unit = [](float v) { return v >= 0.0f && v <= 1.0f; };
  for (uint64_t i = 0; i < size_ && !p->Full(); ++i) {
    const uint8_t status = status_[cam][i];
    const float* r = proportions_[cam] + i * kNumProportions;
    if (status > static_cast<uint8_t>(FeatureStatus::kTooSmall)) {
      p->Add("dataset /camera{}/status entry {}: unknown status {}", cam, i, status);
    } else if (!(unit(r[0]) && unit(r[1]) && unit(r[2]))) {
      p->Add("dataset /camera{}/proportions entry {}: {} {} {} not in [0, 1]", cam, i, r[0], r[1],
             r[2]);
    } else if (area_[cam][i] > pixels) {
      p->Add("dataset /camera{}/hand_area entry {}: {} pixels, more than the image's {}", cam, i,
             area_[cam][i], pixels);
    }
  }
}

// The index must list every entry once, with that entry's proportions.
void PoseDatabase::CheckIndexContent(int cam, Problems* p) const {
  const ProportionIndex& index = index_[cam];
  std::vector<bool> seen(size_);
  uint64_t listed = 0, entries = 0;
  for (uint64_t k = 0; k < size_; ++k) {
    const uint32_t e = index.order[k];  // below size_: CheckIndexBounds
    if (seen[e]) {
      p->Add("dataset /index/camera{}/order: entry {} is listed twice", cam, e);
      return;
    }
    seen[e] = true;
    listed += PairMix(e, index.sorted_proportions + k * kNumProportions);
    entries += PairMix(static_cast<uint32_t>(k), proportions_[cam] + k * kNumProportions);
  }
  if (listed != entries) {
    p->Add("dataset /index/camera{}/sorted_proportions: not the proportions of the entries listed",
           cam);
  }
}

// The lists must hold every entry once, those with a hand in both views in
// the lists and the others last; the graph only entry numbers.
void PoseDatabase::CheckCellIndexContent(Problems* p) const {
  const CellIndex& index = cell_index_;
  std::vector<bool> seen(size_);
  const uint32_t rest = index.list_start[kCellLists];
  for (uint64_t k = 0; k < size_ && !p->Full(); ++k) {
    const uint32_t e = index.list_entries[k];  // below size_: CheckIndexBounds
    const bool both = status_[0][e] == 0 && status_[1][e] == 0;
    if (seen[e]) {
      p->Add("dataset /cell_index/list_entries: entry {} is listed twice", e);
      return;
    }
    seen[e] = true;
    if (both != (k < rest)) {
      p->Add("dataset /cell_index/list_entries: entry {} is {} the lists", e,
             both ? "not in" : "wrongly in");
    }
  }
  uint32_t worst = 0;
  for (uint64_t i = 0; i < size_ * kGraphDegree; ++i) {
    worst = std::max(worst, index.neighbors[i]);
  }
  if (size_ > 0 && worst >= size_) {
    p->Add("dataset /cell_index/neighbors: entry number {} of {} entries", worst, size_);
  }
}

void PoseDatabase::CheckContent() const {
  const std::vector<std::string> problems = ContentProblems(1);
  if (!problems.empty()) throw InputError(path_, problems.front());
}

bool PoseDatabase::Unchanged() const { return storage_->file->Unchanged(); }

std::vector<DatasetInfo> PoseDatabase::Datasets() const {
  std::vector<DatasetInfo> out;
  for (int d = 0; d < kNumDatasets; ++d) {
    const DatasetLocation& loc = storage_->location[d];
    out.push_back({DatasetSpecs()[d].path, loc.offset, loc.bytes, ChecksumString(loc.checksum)});
  }
  return out;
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
