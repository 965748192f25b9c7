// The datasets of the format, shared by the writer and the reader (internal).
#pragma once

#include <hdf5.h>

#include <array>
#include <string>
#include <vector>

namespace handpose::internal {

enum class ElementType { kFloat32, kUint8, kUint32 };

struct DatasetSpec {
  std::string path;
  ElementType type;
  int columns;  // 0: a 1-D dataset
  std::string description;
  std::string units;
  uint64_t rows = 0;  // a fixed number of rows (the index's tables); 0: one per entry
};

inline constexpr int kNumDatasets = 20;
// A camera's 4 feature datasets follow its first; its 3 index datasets
// likewise; the cell index's 5 follow kCellIndex.
enum DatasetId { kAngles = 0, kCamera0 = 1, kCamera1 = 5, kIndex0 = 9, kIndex1 = 12 };
inline constexpr int kCellIndex = 15;
enum CameraDataset { kProportions = 0, kCells = 1, kHandArea = 2, kStatus = 3 };
enum IndexDataset { kOrder = 0, kSortedProportions = 1, kBucketStart = 2 };
enum CellIndexDataset { kCoarse = 0, kFine = 1, kListStart = 2, kListEntries = 3, kNeighbors = 4 };

const std::array<DatasetSpec, kNumDatasets>& DatasetSpecs();

// The rows of dataset `spec` in a database of `entries` entries.
inline uint64_t Rows(const DatasetSpec& spec, uint64_t entries) {
  return spec.rows > 0 ? spec.rows : entries;
}

// Every dataset's attribute holding the checksum of its bytes (ChecksumString).
inline constexpr const char* kChecksumAttribute = "checksum";

// The file type of an element type: explicitly little-endian.
hid_t FileType(ElementType t);
size_t ElementSize(ElementType t);

// Attribute helpers. Strings are fixed-length, NUL-terminated, ASCII.
void WriteStringAttribute(hid_t obj, const char* name, const std::string& value);
void WriteIntAttribute(hid_t obj, const char* name, long long value);
void WriteStringArrayAttribute(hid_t obj, const char* name, const std::vector<std::string>& values);
bool ReadStringAttribute(hid_t obj, const char* name, std::string* value);
bool ReadIntAttribute(hid_t obj, const char* name, long long* value);

// Closes an HDF5 handle of any kind on scope exit.
class H5Handle {
 public:
  explicit H5Handle(hid_t id = -1) : id_(id) {}
  ~H5Handle() { reset(); }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset(hid_t id = -1);
  // Gives up ownership, for a close whose result matters.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_;
};

// Prepares HDF5 once, before any other call into it: its own error printing off
// (we report errors ourselves) and no shutdown at exit.
void SilenceHdf5();

}  // namespace handpose::internal
