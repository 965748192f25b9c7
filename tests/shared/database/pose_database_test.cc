#include "handpose/database/pose_database.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/database/pose_database_writer.h"
#include "test_paths.h"

namespace handpose {
namespace {

namespace fs = std::filesystem;

DatabaseEntry MakeEntry(uint64_t i) {
  DatabaseEntry e;
  for (int d = 0; d < kNumDofs; ++d) e.angles[d] = static_cast<float>(i % 97) + 0.25f * d;
  for (int cam = 0; cam < 2; ++cam) {
    StoredView& v = e.views[cam];
    for (int k = 0; k < kNumProportions; ++k)
      v.proportions[k] = 0.001f * ((i * 7 + k + cam) % 1000);
    for (int k = 0; k < kNumCells; ++k)
      v.cells[k] = static_cast<uint8_t>((i * 31 + k * 3 + cam) & 255);
    v.hand_area = static_cast<uint32_t>(1000 + i + cam);
    v.status = static_cast<uint8_t>(i % 3 == 0 ? 0 : cam);
  }
  return e;
}

std::string WriteDatabase(const std::string& name, uint64_t n, size_t block = 128) {
  const std::string path = test::TempPath("") + name;
  DatabaseHeader header;
  header.grid_spec = "test grid";
  header.mesh_digest = "fnv1a64:0";
  header.hand_shape = "{}";
  header.rig = "rig";
  header.feature_params = "{}";
  header.builder_version = "test";
  header.created_utc = "2026-01-01T00:00:00Z";
  PoseDatabaseWriter writer(path, header, n);
  std::vector<DatabaseEntry> entries;
  for (uint64_t i = 0; i < n; ++i) {
    entries.push_back(MakeEntry(i));
    if (entries.size() == block || i + 1 == n) {
      writer.Append(entries);
      entries.clear();
    }
  }
  writer.Finish();
  return path;
}

void ExpectEqual(const DatabaseEntry& a, const DatabaseEntry& b) {
  EXPECT_EQ(a.angles, b.angles);
  for (int cam = 0; cam < 2; ++cam) {
    EXPECT_EQ(a.views[cam].proportions, b.views[cam].proportions);
    EXPECT_EQ(a.views[cam].cells, b.views[cam].cells);
    EXPECT_EQ(a.views[cam].hand_area, b.views[cam].hand_area);
    EXPECT_EQ(a.views[cam].status, b.views[cam].status);
  }
}

std::string ErrorOf(const std::string& path) {
  try {
    PoseDatabase::Open(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseDatabase, RoundTripMappedAndRead) {
  const std::string path = WriteDatabase("roundtrip.h5", 1000);
  EXPECT_FALSE(fs::exists(path + ".partial"));
  for (auto access : {PoseDatabase::Access::kMap, PoseDatabase::Access::kRead}) {
    const PoseDatabase db = PoseDatabase::Open(path, access);
    EXPECT_EQ(db.mapped(), access == PoseDatabase::Access::kMap);
    ASSERT_EQ(db.size(), 1000u);
    EXPECT_EQ(db.header().grid_spec, "test grid");
    EXPECT_EQ(db.header().created_utc, "2026-01-01T00:00:00Z");
    for (uint64_t i : {0ull, 1ull, 127ull, 128ull, 999ull}) ExpectEqual(db.Entry(i), MakeEntry(i));
    EXPECT_FLOAT_EQ(db.Pose(5)[Dof::kIndexPipFlexion], MakeEntry(5).angles[6]);
  }
}

TEST(PoseDatabase, DatasetsAreAlignedForMapping) {
  const std::string path = WriteDatabase("aligned.h5", 5000);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  for (const char* name : {"/angles", "/camera0/cells", "/camera1/proportions"}) {
    const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
    EXPECT_EQ(H5Dget_offset(ds) % 4096, 0u) << name;
    H5Dclose(ds);
  }
  H5Fclose(file);
}

TEST(PoseDatabase, UnfinishedWriterLeavesNoFile) {
  const std::string path = test::TempPath("unfinished.h5");
  {
    DatabaseHeader header;
    PoseDatabaseWriter writer(path, header, 10);
    const std::vector<DatabaseEntry> some = {MakeEntry(0), MakeEntry(1)};
    writer.Append(some);
    EXPECT_TRUE(fs::exists(writer.partial_path()));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(PoseDatabase, MissingFileOrFolderIsAClearError) {
  EXPECT_NE(ErrorOf("/nonexistent/db.h5").find("/nonexistent/db.h5: no such database"),
            std::string::npos);
  DatabaseHeader header;
  try {
    PoseDatabaseWriter writer("/nonexistent/folder/db.h5", header, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/db.h5"), std::string::npos);
  }
  const std::string text = test::TempPath("not_hdf5.h5");
  std::ofstream(text) << "hello";
  EXPECT_NE(ErrorOf(text).find("not an HDF5 file"), std::string::npos);
}

TEST(PoseDatabase, TruncatedFileIsAClearError) {
  const std::string path = WriteDatabase("truncated.h5", 2000);
  const auto size = fs::file_size(path);
  for (double keep : {0.9, 0.5, 0.1}) {
    const std::string cut = test::TempPath("cut.h5");
    fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, static_cast<uintmax_t>(size * keep));
    const std::string error = ErrorOf(cut);
    EXPECT_NE(error.find(cut), std::string::npos) << keep;
    EXPECT_FALSE(error.empty()) << keep;
  }
}

TEST(PoseDatabase, FlippedHeaderByteIsAClearError) {
  const std::string path = WriteDatabase("flipped.h5", 100);
  for (int offset : {0, 3, 9, 20, 40}) {
    const std::string bad = test::TempPath("flip.h5");
    fs::copy_file(path, bad, fs::copy_options::overwrite_existing);
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(offset);
    char c;
    f.read(&c, 1);
    c ^= 0x5a;
    f.seekp(offset);
    f.write(&c, 1);
    f.close();
    EXPECT_FALSE(ErrorOf(bad).empty()) << "byte " << offset;
  }
}

// Rewrites a root attribute or a dataset of a good file with the raw HDF5 API.
void WithFile(const std::string& path, const std::function<void(hid_t)>& edit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  edit(file);
  H5Fclose(file);
}

TEST(PoseDatabase, WrongVersionIsAClearError) {
  const std::string path = WriteDatabase("version.h5", 10);
  WithFile(path, [](hid_t file) {
    const hid_t attr = H5Aopen(file, "format_version", H5P_DEFAULT);
    const long long v = 99;
    H5Awrite(attr, H5T_NATIVE_LLONG, &v);
    H5Aclose(attr);
  });
  EXPECT_NE(ErrorOf(path).find("format version 99"), std::string::npos) << ErrorOf(path);
}

void ReplaceCells(const std::string& path, hsize_t columns, bool compressed) {
  WithFile(path, [&](hid_t file) {
    H5Ldelete(file, "/camera0/cells", H5P_DEFAULT);
    const hsize_t dims[2] = {10, columns};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (compressed) {
      const hsize_t chunk[2] = {5, columns};
      H5Pset_chunk(dcpl, 2, chunk);
      H5Pset_deflate(dcpl, 4);
    }
    const hid_t ds =
        H5Dcreate2(file, "/camera0/cells", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    std::vector<uint8_t> zeros(10 * columns, 0);
    H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
  });
}

TEST(PoseDatabase, WrongShapeIsAClearError) {
  const std::string path = WriteDatabase("shape.h5", 10);
  ReplaceCells(path, 32, false);
  EXPECT_NE(ErrorOf(path).find("/camera0/cells has shape [10, 32], expected [10, 64]"),
            std::string::npos)
      << ErrorOf(path);
}

TEST(PoseDatabase, CompressedDatasetIsAClearError) {
  const std::string path = WriteDatabase("compressed.h5", 10);
  ReplaceCells(path, 64, true);
  EXPECT_NE(ErrorOf(path).find("compressed"), std::string::npos) << ErrorOf(path);
}

TEST(PoseDatabase, RandomDamageNeverCrashes) {
  const std::string path = WriteDatabase("fuzz.h5", 300);
  const auto size = fs::file_size(path);
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> good((std::istreambuf_iterator<char>(in)), {});
  std::mt19937 rng(1234);
  int errors = 0, opened = 0;
  for (int iteration = 0; iteration < 300; ++iteration) {
    std::vector<char> bytes = good;
    if (iteration % 2 == 0) {
      bytes.resize(std::uniform_int_distribution<size_t>(0, size - 1)(rng));
    } else {
      for (int k = 0; k < 4; ++k) {
        bytes[std::uniform_int_distribution<size_t>(0, size - 1)(rng)] ^=
            static_cast<char>(1 << (rng() % 8));
      }
    }
    const std::string bad = test::TempPath("fuzz_case.h5");
    std::ofstream(bad, std::ios::binary).write(bytes.data(), bytes.size());
    try {
      const PoseDatabase db = PoseDatabase::Open(bad);
      // Damage inside the raw data is not detectable on open; reading it must work.
      uint64_t sum = 0;
      for (uint64_t i = 0; i < db.size(); ++i) sum += db.Entry(i).views[1].cells[63];
      (void)sum;
      ++opened;
      EXPECT_EQ(iteration % 2, 1) << "a truncated file opened";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
      ++errors;
    }
  }
  EXPECT_GT(errors, 150);  // every truncation, and the flips that hit the structure
}

}  // namespace
}  // namespace handpose
