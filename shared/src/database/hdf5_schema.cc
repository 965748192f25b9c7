#include "hdf5_schema.h"

#include <fmt/format.h>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/database/cell_index.h"
#include "handpose/database/database_format.h"

namespace handpose::internal {

const std::array<DatasetSpec, kNumDatasets>& DatasetSpecs() {
  static const std::array<DatasetSpec, kNumDatasets> specs = [] {
    std::array<DatasetSpec, kNumDatasets> s;
    s[kAngles] = {"/angles", ElementType::kFloat32, 21,
                  "joint angles of each entry, columns in the order of the root attribute "
                  "dof_names",
                  "degrees"};
    for (int cam = 0; cam < 2; ++cam) {
      const std::string g = "/camera" + std::to_string(cam);
      const int base = cam == 0 ? kCamera0 : kCamera1;
      s[base + kProportions] = {g + "/proportions", ElementType::kFloat32, 3,
                                "R_tall = H/(H+W), R_topheavy = H_upper/H, R_rightbiased = "
                                "W_right/W of the hand cutout",
                                "ratio"};
      s[base + kCells] = {g + "/cells", ElementType::kUint8, 64,
                          "foreground fraction of each cell of the 8x8 grid over the cutout "
                          "(HLAC M0), row-major from top-left, as round(255 * fraction)",
                          "1/255"};
      s[base + kHandArea] = {g + "/hand_area", ElementType::kUint32, 0,
                             "foreground pixels inside the hand cutout", "pixels"};
      s[base + kStatus] = {g + "/status", ElementType::kUint8, 0,
                           "feature status: 0 ok, 1 no hand in the view, 2 hand too small", "enum"};
      const std::string ig = "/index/camera" + std::to_string(cam);
      const int ibase = cam == 0 ? kIndex0 : kIndex1;
      s[ibase + kOrder] = {ig + "/order", ElementType::kUint32, 0,
                           "entry numbers sorted by the bucket of this camera's proportions "
                           "(ascending within a bucket); views without a hand last",
                           "entry"};
      s[ibase + kSortedProportions] = {ig + "/sorted_proportions", ElementType::kFloat32, 3,
                                       "this camera's proportions of entry order[i]", "ratio"};
      s[ibase + kBucketStart] = {
          ig + "/bucket_start",
          ElementType::kUint32,
          0,
          "order[bucket_start[b] .. bucket_start[b+1]) are the entries "
          "of bucket b = (i * bins + j) * bins + k, where i, j, k = "
          "floor(bins * R) of R_tall, R_topheavy, R_rightbiased; bucket "
          "bins^3 holds the views without a hand (bins: root attribute index_bins)",
          "position in order",
          kIndexBuckets + 2};
    }
    const std::string c = "/cell_index/";
    s[kCellIndex + kCoarse] = {c + "coarse_centroids",
                               ElementType::kUint8,
                               kQueryCells,
                               "the coarse k-means centroids over both cameras' cells (camera "
                               "0's 64, then camera 1's)",
                               "1/255",
                               kCoarseLists};
    s[kCellIndex + kFine] = {c + "fine_centroids",
                             ElementType::kUint8,
                             kQueryCells,
                             "the fine centroids, 64 under each coarse one: fine list "
                             "c * 64 + f belongs to coarse centroid c",
                             "1/255",
                             kCellLists};
    s[kCellIndex + kListStart] = {c + "list_start",
                                  ElementType::kUint32,
                                  0,
                                  "list l is list_entries[list_start[l] .. list_start[l+1]); "
                                  "the last range holds the entries without a hand in both views",
                                  "position in list_entries",
                                  kCellLists + 2};
    s[kCellIndex + kListEntries] = {c + "list_entries", ElementType::kUint32, 0,
                                    "entry numbers by the fine list of their cells (ascending "
                                    "within a list)",
                                    "entry"};
    s[kCellIndex + kNeighbors] = {c + "neighbors", ElementType::kUint32, kGraphDegree,
                                  "the entry's graph neighbours: its 16 nearest on the cells, "
                                  "then the entries that have it among theirs, the last "
                                  "repeated; an entry without a hand in both views lists itself",
                                  "entry"};
    return s;
  }();
  return specs;
}

hid_t FileType(ElementType t) {
  switch (t) {
    case ElementType::kFloat32:
      return H5T_IEEE_F32LE;
    case ElementType::kUint8:
      return H5T_STD_U8LE;
    case ElementType::kUint32:
      return H5T_STD_U32LE;
  }
  return -1;
}

size_t ElementSize(ElementType t) { return t == ElementType::kUint8 ? 1 : 4; }

void H5Handle::reset(hid_t id) {
  if (id_ >= 0) {
    switch (H5Iget_type(id_)) {
      case H5I_FILE:
        H5Fclose(id_);
        break;
      case H5I_GROUP:
        H5Gclose(id_);
        break;
      case H5I_DATASET:
        H5Dclose(id_);
        break;
      case H5I_DATASPACE:
        H5Sclose(id_);
        break;
      case H5I_DATATYPE:
        H5Tclose(id_);
        break;
      case H5I_ATTR:
        H5Aclose(id_);
        break;
      case H5I_GENPROP_LST:
        H5Pclose(id_);
        break;
      default:
        break;
    }
  }
  id_ = id;
}

namespace {
[[noreturn]] void AttributeFailed(const char* name) {
  throw EnvironmentError("HDF5", fmt::format("cannot write the attribute '{}' (disk full?)", name));
}

H5Handle StringType(size_t size) {
  H5Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), size);
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  H5Tset_cset(t.get(), H5T_CSET_ASCII);
  return t;
}
}  // namespace

void WriteStringAttribute(hid_t obj, const char* name, const std::string& value) {
  H5Handle type = StringType(value.size() + 1);
  H5Handle space(H5Screate(H5S_SCALAR));
  H5Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), value.c_str()) < 0) AttributeFailed(name);
}

void WriteIntAttribute(hid_t obj, const char* name, long long value) {
  H5Handle space(H5Screate(H5S_SCALAR));
  H5Handle attr(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_LLONG, &value) < 0) AttributeFailed(name);
}

void WriteStringArrayAttribute(hid_t obj, const char* name,
                               const std::vector<std::string>& values) {
  size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  std::vector<char> buffer(width * values.size(), '\0');
  for (size_t i = 0; i < values.size(); ++i) values[i].copy(&buffer[i * width], width - 1);
  H5Handle type = StringType(width);
  const hsize_t dims[1] = {values.size()};
  H5Handle space(H5Screate_simple(1, dims, nullptr));
  H5Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), buffer.data()) < 0) AttributeFailed(name);
}

bool ReadStringAttribute(hid_t obj, const char* name, std::string* value) {
  if (H5Aexists(obj, name) <= 0) return false;
  H5Handle attr(H5Aopen(obj, name, H5P_DEFAULT));
  if (!attr.valid()) return false;
  H5Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return false;
  H5Handle space(H5Aget_space(attr.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  const size_t size = H5Tget_size(type.get());
  if (size == 0 || size > (64u << 20)) return false;
  std::vector<char> buffer(size + 1, '\0');
  H5Handle mem = StringType(size);
  if (H5Aread(attr.get(), mem.get(), buffer.data()) < 0) return false;
  *value = std::string(buffer.data());
  return true;
}

bool ReadIntAttribute(hid_t obj, const char* name, long long* value) {
  if (H5Aexists(obj, name) <= 0) return false;
  H5Handle attr(H5Aopen(obj, name, H5P_DEFAULT));
  if (!attr.valid()) return false;
  H5Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER) return false;
  H5Handle space(H5Aget_space(attr.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  return H5Aread(attr.get(), H5T_NATIVE_LLONG, value) >= 0;
}

void SilenceHdf5() {
  static const bool done = [] {
    // No library shutdown at exit: after a failed close (a full disk) HDF5 1.10
    // keeps a half-closed file that crashes its own atexit handler. Every file
    // is closed explicitly, so the shutdown has nothing left to do.
    H5dont_atexit();
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

}  // namespace handpose::internal
