// The datasets of format version 1, shared by the writer and the reader (internal).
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
  int columns;  // 0: a 1-D dataset of num_entries values
  std::string description;
  std::string units;
};

inline constexpr int kNumDatasets = 9;
enum DatasetId { kAngles = 0, kCamera0 = 1, kCamera1 = 5 };  // a camera's 4 follow its first
enum CameraDataset { kProportions = 0, kCells = 1, kHandArea = 2, kStatus = 3 };

const std::array<DatasetSpec, kNumDatasets>& DatasetSpecs();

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

// Turns HDF5's own error printing off once: we report errors ourselves.
void SilenceHdf5();

}  // namespace handpose::internal
