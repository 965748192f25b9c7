#include "handpose/database/pose_database.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/database/pose_database_writer.h"
#include "test_paths.h"

namespace handpose {
namespace {

namespace fs = std::filesystem;

// A valid entry: every angle within its DOF's range, proportions in [0, 1).
DatabaseEntry MakeEntry(uint64_t i) {
  DatabaseEntry e;
  for (int d = 0; d < kNumDofs; ++d) {
    const DofInfo& info = DofTable()[d];
    e.angles[d] =
        static_cast<float>(info.min_deg + (info.max_deg - info.min_deg) *
                                              static_cast<double>((i * 13 + d) % 100) / 100.0);
  }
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

std::string WriteDatabase(const std::string& name, uint64_t n, size_t block = 128,
                          const std::function<void(uint64_t, DatabaseEntry*)>& edit = {}) {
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
    if (edit) edit(i, &entries.back());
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

// Everything a reader serves: every entry and both cameras' index.
std::vector<char> ServedContent(const PoseDatabase& db) {
  std::vector<char> out;
  const auto add = [&](const void* p, size_t n) {
    out.insert(out.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
  };
  add(db.angles(), db.size() * kNumDofs * 4);
  for (int cam = 0; cam < 2; ++cam) {
    add(db.proportions(cam), db.size() * kNumProportions * 4);
    add(db.cells(cam), db.size() * kNumCells);
    add(db.hand_area(cam), db.size() * 4);
    add(db.status(cam), db.size());
    add(db.index(cam).order, db.size() * 4);
    add(db.index(cam).sorted_proportions, db.size() * kNumProportions * 4);
    add(db.index(cam).bucket_start, (kIndexBuckets + 2) * 4);
  }
  return out;
}

// Byte flips anywhere, the datasets included, and truncations: every damaged
// copy is refused at open, or serves exactly what the good file serves (a flip
// in the padding between aligned datasets); never a crash, never other data.
TEST(PoseDatabase, DamageIsRefusedOrHarmless) {
  const std::string path = WriteDatabase("fuzz.h5", 300);
  const auto size = fs::file_size(path);
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> good((std::istreambuf_iterator<char>(in)), {});
  const std::vector<char> served = ServedContent(PoseDatabase::Open(path));
  // Where the per-entry datasets are, so that half the flips land in their data.
  std::vector<std::pair<uint64_t, uint64_t>> data;
  WithFile(path, [&](hid_t file) {
    for (const char* name : {"/angles", "/camera0/cells", "/camera1/status", "/camera0/hand_area",
                             "/index/camera1/order", "/camera1/proportions"}) {
      const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
      data.push_back({H5Dget_offset(ds), H5Dget_storage_size(ds)});
      H5Dclose(ds);
    }
  });
  std::mt19937 rng(1234);
  int refused = 0, harmless = 0;
  for (int iteration = 0; iteration < 400; ++iteration) {
    std::vector<char> bytes = good;
    if (iteration % 4 == 0) {
      bytes.resize(std::uniform_int_distribution<size_t>(0, size - 1)(rng));
    } else {
      size_t at = std::uniform_int_distribution<size_t>(0, size - 1)(rng);
      if (iteration % 2 == 1) {
        const auto& [offset, bytes_in] = data[rng() % data.size()];
        at = offset + std::uniform_int_distribution<size_t>(0, bytes_in - 1)(rng);
      }
      bytes[at] ^= static_cast<char>(1 << (rng() % 8));
    }
    const std::string bad = test::TempPath("fuzz_case.h5");
    std::ofstream(bad, std::ios::binary).write(bytes.data(), bytes.size());
    try {
      const PoseDatabase db = PoseDatabase::Open(bad);
      EXPECT_EQ(ServedContent(db), served) << "iteration " << iteration << ": damage served";
      EXPECT_NE(iteration % 4, 0) << "a truncated file opened";
      ++harmless;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
      ++refused;
    }
  }
  EXPECT_GT(refused, 300);  // every truncation and every flip in the data
}

// Values no builder writes are refused, naming the dataset and the entry, even
// when the checksums agree (a writer that stored them).
TEST(PoseDatabase, ImpossibleValuesAreRefused) {
  const auto refused = [](const std::string& name, std::function<void(DatabaseEntry*)> edit) {
    const std::string path = WriteDatabase(name, 20, 128, [&](uint64_t i, DatabaseEntry* e) {
      if (i == 7) edit(e);
    });
    return ErrorOf(path);
  };
  EXPECT_NE(refused("nan.h5", [](DatabaseEntry* e) { e->angles[6] = std::nanf(""); })
                .find("dataset /angles entry 7: index_pip_flexion = nan is outside its range"),
            std::string::npos);
  EXPECT_NE(refused("huge.h5", [](DatabaseEntry* e) { e->angles[0] = 1e30f; })
                .find("dataset /angles entry 7: thumb_cm_flexion = 1e+30"),
            std::string::npos);
  EXPECT_NE(refused("status.h5", [](DatabaseEntry* e) { e->views[1].status = 9; })
                .find("dataset /camera1/status entry 7: unknown status 9"),
            std::string::npos);
  EXPECT_NE(refused("prop.h5", [](DatabaseEntry* e) { e->views[0].proportions[2] = 1.5f; })
                .find("dataset /camera0/proportions entry 7"),
            std::string::npos);
}

TEST(PoseDatabase, DamagedDataIsListedByContentProblems) {
  const std::string path = WriteDatabase("problems.h5", 50);
  WithFile(path, [](hid_t file) {
    const hid_t ds = H5Dopen2(file, "/camera1/cells", H5P_DEFAULT);
    std::vector<uint8_t> cells(50 * 64);
    H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data());
    cells[700] ^= 1;
    H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data());
    H5Dclose(ds);
  });
  EXPECT_NE(ErrorOf(path).find("dataset /camera1/cells: checksum"), std::string::npos);
  const PoseDatabase db =
      PoseDatabase::Open(path, PoseDatabase::Access::kMap, PoseDatabase::Content::kLater);
  const std::vector<std::string> problems = db.ContentProblems();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("the data is damaged"), std::string::npos);
}

// The graph is not checked at every open (32 numbers an entry): the content
// check names a neighbour that is no entry, besides the checksum.
TEST(PoseDatabase, DamagedGraphIsListedByContentProblems) {
  const std::string path = WriteDatabase("graph.h5", 60);
  WithFile(path, [](hid_t file) {
    const hid_t ds = H5Dopen2(file, "/cell_index/neighbors", H5P_DEFAULT);
    std::vector<uint32_t> neighbors(60 * kGraphDegree);
    H5Dread(ds, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, neighbors.data());
    neighbors[5] = 999999;
    H5Dwrite(ds, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, neighbors.data());
    H5Dclose(ds);
  });
  const PoseDatabase db =
      PoseDatabase::Open(path, PoseDatabase::Access::kMap, PoseDatabase::Content::kLater);
  const std::vector<std::string> problems = db.ContentProblems();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("/cell_index/neighbors: checksum"), std::string::npos);
  EXPECT_NE(problems[1].find("/cell_index/neighbors: entry number 999999 of 60"),
            std::string::npos);
}

// Every entry with both views is in one list, the others after the lists, and
// each indexed entry's graph row starts with its nearest other entry.
TEST(PoseDatabase, CellIndexListsAndGraph) {
  const std::string path = WriteDatabase("cell_index.h5", 300);
  const PoseDatabase db = PoseDatabase::Open(path);
  const CellIndex& index = db.cell_index();
  std::vector<int> seen(db.size());
  const uint32_t rest = index.list_start[kCellLists];
  for (uint32_t pos = 0; pos < db.size(); ++pos) {
    const uint32_t e = index.list_entries[pos];
    ++seen[e];
    EXPECT_EQ(pos < rest, db.status(0)[e] == 0 && db.status(1)[e] == 0) << "entry " << e;
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(db.size()));
  for (uint32_t e = 0; e < db.size(); ++e) {
    const uint32_t* row = index.neighbors + size_t{e} * kGraphDegree;
    if (db.status(0)[e] != 0 || db.status(1)[e] != 0) {
      EXPECT_EQ(row[0], e);
      continue;
    }
    std::array<uint8_t, kQueryCells> q;
    std::copy_n(db.cells(0) + size_t{e} * kNumCells, kNumCells, q.begin());
    std::copy_n(db.cells(1) + size_t{e} * kNumCells, kNumCells, q.begin() + kNumCells);
    uint32_t nearest = UINT32_MAX;
    for (uint32_t f = 0; f < db.size(); ++f) {
      if (f == e || db.status(0)[f] != 0 || db.status(1)[f] != 0) continue;
      nearest = std::min(nearest, CellDistance(q.data(), db.cells(0) + size_t{f} * kNumCells,
                                               db.cells(1) + size_t{f} * kNumCells));
    }
    EXPECT_EQ(CellDistance(q.data(), db.cells(0) + size_t{row[0]} * kNumCells,
                           db.cells(1) + size_t{row[0]} * kNumCells),
              nearest)
        << "entry " << e;
  }
}

TEST(PoseDatabase, WritersRefuseADatabaseThatIsOpen) {
  const std::string path = WriteDatabase("locked.h5", 10);
  DatabaseHeader header;
  {
    const PoseDatabase db = PoseDatabase::Open(path);
    try {
      PoseDatabaseWriter writer(path, header, 10);
      FAIL() << "an open database was overwritten";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is open in a running program"), std::string::npos);
    }
    EXPECT_THROW(CheckDatabaseOutput(path, 10, header), InputError);
  }
  EXPECT_NO_THROW(CheckDatabaseOutput(path, 10, header));  // closed: the lock is gone
}

TEST(PoseDatabase, RewrittenInPlaceIsNoticed) {
  const std::string path = WriteDatabase("inplace.h5", 10);
  const PoseDatabase db = PoseDatabase::Open(path);
  EXPECT_TRUE(db.Unchanged());
  std::fstream(path, std::ios::in | std::ios::out | std::ios::binary).write("\x89HDF", 4);
  EXPECT_FALSE(db.Unchanged());
}

TEST(PoseDatabaseDeathTest, TruncatedWhileMappedIsOneLine) {
  const std::string path = WriteDatabase("sigbus.h5", 3000);
  EXPECT_EXIT(
      {
        const PoseDatabase db = PoseDatabase::Open(path, PoseDatabase::Access::kMap);
        fs::resize_file(path, 4096);
        volatile uint32_t sum = 0;
        for (uint64_t i = 0; i < db.size(); ++i) sum = sum + db.cells(1)[i * kNumCells];
        std::exit(0);
      },
      ::testing::ExitedWithCode(kExitBadInput), "sigbus.h5: the database file was truncated");
}

}  // namespace
}  // namespace handpose
