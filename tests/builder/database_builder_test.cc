#include "handpose/builder/database_builder.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "handpose/core/error.h"
#include "handpose/database/pose_database.h"
#include "test_paths.h"

namespace handpose {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class DatabaseBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
    dir_ = test::TempPath("builder_test");
    fs::create_directories(dir_);
    grid_ = dir_ + "/grid.yaml";
    std::ofstream(grid_)
        << "patterns:\n"
           "  - name: g\n"
           "    axes:\n"
           "      - {forearm_rotation: [-60, 0, 60]}\n"
           "      - {index_mcp_flexion: [0, 45, 90], index_pip_flexion: [0, 50, 100]}\n"
           "      - {thumb_cm_flexion: [0, 30]}\n"
           "  - name: n\n"
           "    sample: natural\n"
           "    count: 60\n"
           "    seed: 5\n";
  }
  BuildOptions Options(const std::string& out) const {
    BuildOptions o;
    o.grid_path = grid_;
    o.out_path = dir_ + "/" + out;
    o.mesh_path = test::MeshPath();
    o.rig_path = test::RigPath();
    o.block_size = 16;
    o.progress = false;
    fs::remove(o.out_path);
    fs::remove(o.out_path + ".journal");
    return o;
  }
  std::string dir_, grid_;
};

TEST_F(DatabaseBuilderTest, SameBytesWhateverTheThreadCount) {
  BuildOptions one = Options("one.h5");
  one.threads = 1;
  BuildOptions two = Options("two.h5");
  two.threads = 2;
  const BuildResult r = BuildDatabase(one);
  BuildDatabase(two);
  EXPECT_EQ(r.entries, 78u);
  EXPECT_EQ(r.failed_views, 0u);
  EXPECT_FALSE(fs::exists(one.out_path + ".journal"));
  EXPECT_EQ(Bytes(one.out_path), Bytes(two.out_path));
  const PoseDatabase db = PoseDatabase::Open(one.out_path);
  EXPECT_EQ(db.size(), 78u);
  EXPECT_FLOAT_EQ(db.Pose(3)[Dof::kIndexMcpFlexion], 45);  // entry 3: rotation 0, index 1, thumb 1
  EXPECT_FLOAT_EQ(db.Pose(3)[Dof::kThumbCmFlexion], 30);
  EXPECT_EQ(db.status(0)[0], 0);
  EXPECT_GT(db.hand_area(1)[0], 1000u);
}

TEST_F(DatabaseBuilderTest, InterruptedBuildLeavesNoDatabaseAndResumes) {
  const BuildOptions full = Options("full.h5");
  BuildDatabase(full);
  BuildOptions cut = Options("cut.h5");
  std::atomic<bool> stop{true};  // stop before the first block
  BuildResult r = BuildDatabase(cut, &stop);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(fs::exists(cut.out_path));
  EXPECT_TRUE(fs::exists(cut.out_path + ".journal"));
  // Without --resume the journal is not thrown away silently.
  EXPECT_THROW(BuildDatabase(cut), InputError);
  cut.resume = true;
  r = BuildDatabase(cut);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(Bytes(cut.out_path), Bytes(full.out_path));
}

TEST_F(DatabaseBuilderTest, ResumeDropsAHalfWrittenBlockAndRejectsAnotherBuild) {
  const BuildOptions full = Options("full2.h5");
  BuildDatabase(full);
  // A kill in the middle of writing a block leaves part of a record behind.
  BuildOptions part = Options("part.h5");
  std::atomic<bool> stop_now{true};
  BuildDatabase(part, &stop_now);
  std::ofstream(part.out_path + ".journal", std::ios::app | std::ios::binary) << "half a record";
  part.resume = true;
  const BuildResult r = BuildDatabase(part);
  EXPECT_EQ(r.resumed_from, 0u);
  EXPECT_EQ(Bytes(part.out_path), Bytes(full.out_path));
  // A journal from another grid is refused.
  BuildOptions other = Options("other.h5");
  BuildDatabase(other, &stop_now);
  std::ofstream(grid_, std::ios::app) << "  - name: extra\n    sample: uniform\n    count: 3\n";
  other.resume = true;
  try {
    BuildDatabase(other);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another build"), std::string::npos) << e.what();
  }
}

TEST_F(DatabaseBuilderTest, BadInputIsAClearErrorAndNoFile) {
  BuildOptions o = Options("bad.h5");
  o.mesh_path = "/nonexistent/hand.glb";
  EXPECT_THROW(BuildDatabase(o), InputError);
  EXPECT_FALSE(fs::exists(o.out_path));
  o = Options("bad.h5");
  o.out_path = "/nonexistent/folder/db.h5";
  try {
    BuildDatabase(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/db.h5"), std::string::npos);
  }
  o = Options("bad.h5");
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(BuildDatabase(o), InputError);
}

}  // namespace
}  // namespace handpose
