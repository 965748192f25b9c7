// A pose database opened for reading: the HDF5 file's datasets memory-mapped
// (the file is checked first: format, version, layout, types, sizes, offsets),
// or read into memory where mapping is impossible. While it is open the file
// holds a shared lock, so that `handdb build` and `merge` refuse to overwrite it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "handpose/database/cell_index.h"
#include "handpose/database/database_format.h"

namespace handpose {

// One camera's proportion index (docs/database-format.md): the entries sorted by
// the bucket of their proportions.
struct ProportionIndex {
  const uint32_t* order = nullptr;            // size() entry numbers
  const float* sorted_proportions = nullptr;  // size() x 3, proportions of order[i]
  const uint32_t* bucket_start = nullptr;     // kIndexBuckets + 2 positions in order
};

// Where one dataset is in the file (to look inside with other tools).
struct DatasetInfo {
  std::string path;     // e.g. "/camera0/cells"
  uint64_t offset = 0;  // of its first byte in the file
  uint64_t bytes = 0;
  std::string checksum;  // as stored, "xxh3_64:<hex>"
};

class PoseDatabase {
 public:
  enum class Access {
    kMapOrRead,  // map; read into memory if the mapping fails
    kMap,        // map or fail
    kRead,       // read into memory
  };
  enum class Content {
    kCheck,  // Open also runs CheckContent(): checksums and values
    kLater,  // the caller runs CheckContent() (e.g. on another thread) or trusts the file
  };

  // Throws InputError naming the file and the problem: missing, not HDF5,
  // corrupt or truncated, another format or version, a dataset of the wrong
  // type, shape, layout or filters, data outside the file, and with
  // Content::kCheck whatever CheckContent() finds.
  static PoseDatabase Open(const std::string& path, Access access = Access::kMapOrRead,
                           Content content = Content::kCheck);

  PoseDatabase(PoseDatabase&&) noexcept;
  PoseDatabase& operator=(PoseDatabase&&) noexcept;
  ~PoseDatabase();

  // What is wrong with the data, one line each (at most `max_problems`): a
  // dataset whose checksum differs from the stored one, and values no builder
  // writes (angles outside the DOF table's ranges, non-finite floats,
  // proportions outside [0, 1], unknown status codes, an index that is not a
  // permutation of the entries, a graph neighbour that is no entry). Empty: the data is as the
  // builder wrote it. Reads every byte once: about 20 ms for 771k entries in the page cache.
  std::vector<std::string> ContentProblems(size_t max_problems = 10) const;
  // Throws InputError with the first of ContentProblems().
  void CheckContent() const;
  // False when the file was written to or truncated since it was opened (a
  // database must be replaced by rename, never in place).
  bool Unchanged() const;

  std::vector<DatasetInfo> Datasets() const;

  uint64_t size() const { return size_; }
  const DatabaseHeader& header() const { return header_; }
  const std::string& path() const { return path_; }
  bool mapped() const { return mapped_; }

  // Row-major arrays of size() rows.
  const float* angles() const { return angles_; }                        // x kNumDofs
  const float* proportions(int cam) const { return proportions_[cam]; }  // x kNumProportions
  const uint8_t* cells(int cam) const { return cells_[cam]; }            // x kNumCells
  const uint32_t* hand_area(int cam) const { return area_[cam]; }
  const uint8_t* status(int cam) const { return status_[cam]; }
  const ProportionIndex& index(int cam) const { return index_[cam]; }
  const CellIndex& cell_index() const { return cell_index_; }

  HandPose Pose(uint64_t i) const;
  DatabaseEntry Entry(uint64_t i) const;

 private:
  PoseDatabase() = default;
  void PointAtDatasets();
  void CheckIndexBounds() const;
  // Throws InputError(`corrupt`) unless starts[0, count) rise, within size();
  // InputError(`uncovered`) unless they go from 0 to size().
  void CheckStarts(const uint32_t* starts, int count, const std::string& corrupt,
                   const std::string& uncovered) const;
  // Throws InputError(`corrupt`) unless values[0, count) are all entry numbers.
  void CheckEntryNumbers(const uint32_t* values, uint64_t count, const std::string& corrupt) const;
  struct Problems;
  void CheckAngles(Problems* p) const;
  void CheckViews(int cam, Problems* p) const;
  void CheckIndexContent(int cam, Problems* p) const;
  void CheckCellIndexContent(Problems* p) const;
  struct Storage;
  std::string path_;
  DatabaseHeader header_;
  uint64_t size_ = 0;
  bool mapped_ = false;
  std::unique_ptr<Storage> storage_;
  const float* angles_ = nullptr;
  const float* proportions_[2] = {nullptr, nullptr};
  const uint8_t* cells_[2] = {nullptr, nullptr};
  const uint32_t* area_[2] = {nullptr, nullptr};
  const uint8_t* status_[2] = {nullptr, nullptr};
  ProportionIndex index_[2];
  CellIndex cell_index_;
};

}  // namespace handpose
