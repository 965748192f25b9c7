#include "handpose/matcher/pose_search.h"

#include <gtest/gtest.h>

#include <random>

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

class PoseSearchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string(test::TempPath("search_test.h5"));
    std::mt19937 rng(3);
    DatabaseHeader header;
    const int n = 20000;
    PoseDatabaseWriter writer(*path_, header, n);
    std::vector<DatabaseEntry> entries(n);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < kNumDofs; ++d) {
        const DofInfo& info = DofTable()[d];
        entries[i].angles[d] =
            static_cast<float>(info.min_deg + (info.max_deg - info.min_deg) * (i % 90) / 90.0);
      }
      entries[i].views = {RandomView(rng), RandomView(rng)};
    }
    writer.Append(entries);
    writer.Finish();
    db_ = new PoseDatabase(PoseDatabase::Open(*path_));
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

}  // namespace
}  // namespace handpose
