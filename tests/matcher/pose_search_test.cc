#include "handpose/matcher/pose_search.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>

#include "handpose/database/cell_index.h"
#include "handpose/database/pose_database_writer.h"
#include "test_paths.h"

namespace handpose {
namespace {

StoredView RandomView(std::mt19937& rng) {
  StoredView v;
  std::uniform_real_distribution<float> p(0.3f, 0.8f);
  for (float& x : v.proportions) x = p(rng);
  for (uint8_t& c : v.cells) c = static_cast<uint8_t>(rng() % 256);
  v.hand_area = 1000 + rng() % 3000;
  v.status = rng() % 50 == 0 ? 1 : 0;  // a few views without a hand
  if (v.status != 0) v = StoredView{0, {}, {}, 0, 1};
  return v;
}

// Writes `entries` as a database at `path` and opens it.
PoseDatabase* WriteAndOpen(const std::string& path, const std::vector<DatabaseEntry>& entries) {
  PoseDatabaseWriter writer(path, DatabaseHeader{}, entries.size());
  writer.Append(entries);
  writer.Finish();
  return new PoseDatabase(PoseDatabase::Open(path));
}

class PoseSearchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string(test::TempPath("search_test.h5"));
    std::mt19937 rng(3);
    const int n = 20000;
    std::vector<DatabaseEntry> entries(n);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < kNumDofs; ++d) {
        const DofInfo& info = DofTable()[d];
        entries[i].angles[d] =
            static_cast<float>(info.min_deg + (info.max_deg - info.min_deg) * (i % 90) / 90.0);
      }
      entries[i].views = {RandomView(rng), RandomView(rng)};
    }
    db_ = WriteAndOpen(*path_, entries);
  }
  static void TearDownTestSuite() {
    delete db_;
    delete path_;
  }
  static std::string* path_;
  static PoseDatabase* db_;
};
std::string* PoseSearchTest::path_ = nullptr;
PoseDatabase* PoseSearchTest::db_ = nullptr;

TEST_F(PoseSearchTest, IndexAgreesWithTheLinearScanOfTheSameRule) {
  for (Stage2Cells cells : {Stage2Cells::kOtherCamera, Stage2Cells::kBothCameras}) {
    SearchOptions o;
    o.cells = cells;
    o.k = 5;
    const TwoStageSearch index(*db_, o);
    const LinearTwoStageSearch linear(*db_, o);
    std::mt19937 rng(8);
    int widened = 0;
    for (int q = 0; q < 300; ++q) {
      QueryViews query = {RandomView(rng), RandomView(rng)};
      query[0].status = query[1].status = 0;
      if (q % 10 == 0) query[0].proportions = {0.05f, 0.95f, 0.5f};  // far from everything
      if (q % 10 == 0) query[0].hand_area = 99999;
      SearchResult a, b;
      index.Search(query, &a);
      linear.Search(query, &b);
      ASSERT_TRUE(a.hand);
      EXPECT_EQ(a.stage1_camera, b.stage1_camera);
      EXPECT_EQ(a.candidates, b.candidates);
      EXPECT_EQ(a.widenings, b.widenings);
      ASSERT_EQ(a.neighbors.size(), b.neighbors.size());
      for (size_t i = 0; i < a.neighbors.size(); ++i) {
        EXPECT_EQ(a.neighbors[i].entry, b.neighbors[i].entry) << "query " << q;
        EXPECT_EQ(a.neighbors[i].distance, b.neighbors[i].distance);
      }
      widened += a.widenings > 0;
    }
    EXPECT_GE(widened, 30);  // the far queries needed wider thresholds
  }
}

TEST_F(PoseSearchTest, BiggerHandRegionScreensAndTheOtherCameraRanks) {
  SearchOptions o;
  o.cells = Stage2Cells::kOtherCamera;
  o.k = 1;
  const TwoStageSearch search(*db_, o);
  // Query = entry 123 exactly: it must be found, at distance 0.
  const DatabaseEntry e = db_->Entry(123);
  QueryViews q = e.views;
  if (q[0].status != 0 || q[1].status != 0) GTEST_SKIP();
  SearchResult r;
  search.Search(q, &r);
  EXPECT_EQ(r.stage1_camera, q[1].hand_area > q[0].hand_area ? 1 : 0);
  ASSERT_EQ(r.neighbors.size(), 1u);
  EXPECT_EQ(r.neighbors[0].entry, 123u);
  EXPECT_EQ(r.neighbors[0].distance, 0.0f);
}

TEST_F(PoseSearchTest, NoHandAndOneView) {
  const TwoStageSearch search(*db_, SearchOptions{});
  QueryViews none{};
  none[0].status = none[1].status = 1;
  SearchResult r;
  search.Search(none, &r);
  EXPECT_FALSE(r.hand);
  EXPECT_TRUE(r.neighbors.empty());
  QueryViews one = db_->Entry(7).views;
  one[0].status = 1;
  one[1].status = 0;
  search.Search(one, &r);
  EXPECT_TRUE(r.hand);
  EXPECT_EQ(r.stage1_camera, 1);
  EXPECT_FALSE(r.neighbors.empty());
}

TEST_F(PoseSearchTest, ExhaustiveFindsNoWorseThanTheTwoStageRule) {
  SearchOptions o;
  o.k = 1;
  const TwoStageSearch two(*db_, o);
  const ExhaustiveSearch all(*db_, o);
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    QueryViews q = {RandomView(rng), RandomView(rng)};
    q[0].status = q[1].status = 0;
    SearchResult a, b;
    two.Search(q, &a);
    all.Search(q, &b);
    EXPECT_LE(b.neighbors[0].distance, a.neighbors[0].distance);
  }
}

// Cells on a smooth 4-dimensional family, as rendered silhouettes lie on the
// pose space's few dimensions (a uniform random cloud in 128 dimensions has
// no neighbourhoods for any index to find). Every 40th entry lacks a view.
class ManifoldCells {
 public:
  ManifoldCells() {
    std::mt19937 rng(11);
    std::normal_distribution<double> w(0, 1.2);
    std::uniform_real_distribution<double> phase(0, 6.3);
    for (auto& row : weights_)
      for (double& x : row) x = w(rng);
    for (double& b : phases_) b = phase(rng);
  }
  QueryViews At(const std::array<double, 4>& z) const {
    QueryViews v;
    for (int c = 0; c < kQueryCells; ++c) {
      double t = phases_[c];
      for (int k = 0; k < 4; ++k) t += weights_[c][k] * z[k];
      v[c / kNumCells].cells[c % kNumCells] =
          static_cast<uint8_t>(std::lround(127.5 + 127.5 * std::sin(t)));
    }
    for (StoredView& view : v) {
      view.proportions = {0.5f, 0.5f, 0.5f};
      view.hand_area = 2000;
    }
    return v;
  }

 private:
  std::array<std::array<double, 4>, kQueryCells> weights_;
  std::array<double, kQueryCells> phases_;
};

std::array<double, 4> RandomLatent(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 3);
  return {u(rng), u(rng), u(rng), u(rng)};
}

class GraphSearchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string(test::TempPath("graph_search_test.h5"));
    std::mt19937 rng(4);
    const int n = 30000;
    std::vector<DatabaseEntry> entries(n);
    for (int i = 0; i < n; ++i) {
      entries[i].views = cells_.At(RandomLatent(rng));
      if (i % 40 == 7) entries[i].views[i % 2] = StoredView{{}, {}, 0, 1};
    }
    db_ = WriteAndOpen(*path_, entries);
  }
  static void TearDownTestSuite() {
    delete db_;
    delete path_;
  }
  static const ManifoldCells cells_;
  static std::string* path_;
  static PoseDatabase* db_;
};
const ManifoldCells GraphSearchTest::cells_;
std::string* GraphSearchTest::path_ = nullptr;
PoseDatabase* GraphSearchTest::db_ = nullptr;

TEST_F(GraphSearchTest, FindsTheExactNearestEntriesAlmostAlways) {
  SearchOptions o;
  o.k = 10;
  const GraphSearch graph(*db_, o);
  const ExhaustiveSearch exact(*db_, o);
  std::mt19937 rng(9);
  int first = 0, of_ten = 0;
  const int queries = 200;
  for (int q = 0; q < queries; ++q) {
    const QueryViews query = cells_.At(RandomLatent(rng));
    SearchResult a, b;
    graph.Search(query, &a);
    exact.Search(query, &b);
    ASSERT_EQ(a.neighbors.size(), 10u);
    ASSERT_EQ(b.neighbors.size(), 10u);
    EXPECT_LT(a.candidates, db_->size() / 10);  // a small part of the database was measured
    first += a.neighbors[0].entry == b.neighbors[0].entry;
    for (const Neighbor& n : a.neighbors) {
      const DatabaseEntry e = db_->Entry(n.entry);
      EXPECT_TRUE(e.views[0].status == 0 && e.views[1].status == 0);
      for (const Neighbor& m : b.neighbors) of_ten += m.entry == n.entry;
    }
    for (size_t i = 1; i < a.neighbors.size(); ++i) {
      EXPECT_LE(a.neighbors[i - 1].distance, a.neighbors[i].distance);
    }
  }
  EXPECT_GE(first, queries * 97 / 100);
  EXPECT_GE(of_ten, queries * 10 * 95 / 100);
}

// Twenty entries in 8,192 lists: most lists are empty, the start must skip them.
TEST_F(GraphSearchTest, ATinyDatabaseIsSearchedWhole) {
  std::mt19937 rng(6);
  std::vector<DatabaseEntry> entries(20);
  for (DatabaseEntry& e : entries) e.views = cells_.At(RandomLatent(rng));
  const std::unique_ptr<PoseDatabase> tiny(WriteAndOpen(test::TempPath("tiny.h5"), entries));
  SearchOptions o;
  o.k = 3;
  const GraphSearch graph(*tiny, o);
  const ExhaustiveSearch exact(*tiny, o);
  for (int q = 0; q < 50; ++q) {
    const QueryViews query = cells_.At(RandomLatent(rng));
    SearchResult a, b;
    graph.Search(query, &a);
    exact.Search(query, &b);
    ASSERT_EQ(a.neighbors.size(), 3u);
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ(a.neighbors[i].entry, b.neighbors[i].entry);
  }
}

TEST_F(GraphSearchTest, MoreNeighboursThanEfAreAllReturned) {
  SearchOptions o;
  o.k = 2 * o.ef;  // ef is raised to k
  const GraphSearch search(*db_, o);
  SearchResult r;
  search.Search(db_->Entry(0).views, &r);
  EXPECT_EQ(r.neighbors.size(), static_cast<size_t>(o.k));
}

TEST_F(GraphSearchTest, AnEntryFindsItselfAndOneViewFallsBackToTheTwoStageRule) {
  const GraphSearch search(*db_, SearchOptions{});
  SearchResult r;
  for (uint32_t e : {0u, 123u, 29999u}) {
    search.Search(db_->Entry(e).views, &r);
    ASSERT_FALSE(r.neighbors.empty());
    EXPECT_EQ(r.neighbors[0].entry, e);
    EXPECT_EQ(r.neighbors[0].distance, 0.0f);
  }
  QueryViews one = db_->Entry(5).views;
  one[0] = StoredView{{}, {}, 0, 1};
  search.Search(one, &r);
  EXPECT_TRUE(r.hand);
  EXPECT_EQ(r.stage1_camera, 1);
  EXPECT_FALSE(r.neighbors.empty());
}

}  // namespace
}  // namespace handpose
