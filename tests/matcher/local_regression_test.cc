#include "handpose/matcher/local_regression.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "handpose/core/error.h"
#include "handpose/database/pose_database_writer.h"
#include "test_paths.h"

namespace handpose {
namespace {

constexpr int kRow = 2 * kNumCells;

// Cells that are an affine function of two latent values (u, v) in [0, 1],
// rounded to bytes, as a pose's cells change with two of its angles.
std::array<uint8_t, kRow> CellsAt(double u, double v) {
  std::array<uint8_t, kRow> cells;
  for (int d = 0; d < kRow; ++d) {
    const double a = std::sin(d * 0.7) * 90, b = std::cos(d * 1.3) * 90;
    cells[d] = static_cast<uint8_t>(
        std::lround(std::clamp(128 + a * (u - 0.5) + b * (v - 0.5), 0.0, 255.0)));
  }
  return cells;
}

// Angle d at (u, v): affine in both, inside the DOF's range.
double AngleAt(int d, double u, double v) {
  const DofInfo& dof = DofTable()[d];
  return dof.min_deg + (dof.max_deg - dof.min_deg) * (0.1 + 0.5 * u + 0.1 * v * (1 + d % 3));
}

// A camera's proportions at (u, v), smooth in both.
std::array<float, kNumProportions> ProportionsAt(int cam, double u, double v) {
  return {static_cast<float>(0.4 + 0.2 * u * v + 0.05 * cam),
          static_cast<float>(0.5 + 0.1 * std::sin(3 * u + v)), static_cast<float>(0.45 + 0.1 * v)};
}

QueryViews ViewsOf(const std::array<uint8_t, kRow>& cells, double u, double v) {
  QueryViews q;
  for (int cam = 0; cam < 2; ++cam) {
    std::copy_n(cells.begin() + cam * kNumCells, kNumCells, q[cam].cells.begin());
    q[cam].proportions = ProportionsAt(cam, u, v);
  }
  return q;
}

class LocalRegressionTest : public ::testing::Test {
 protected:
  // A 21 x 21 grid of (u, v), an entry each.
  static void SetUpTestSuite() {
    path_ = new std::string(test::TempPath("local_regression_test.h5"));
    std::vector<DatabaseEntry> entries;
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        const double u = i / 20.0, v = j / 20.0;
        DatabaseEntry e;
        for (int d = 0; d < kNumDofs; ++d) e.angles[d] = static_cast<float>(AngleAt(d, u, v));
        const auto cells = CellsAt(u, v);
        for (int cam = 0; cam < 2; ++cam) {
          std::copy_n(cells.begin() + cam * kNumCells, kNumCells, e.views[cam].cells.begin());
          e.views[cam].proportions = ProportionsAt(cam, u, v);
          e.views[cam].hand_area = 2000;
        }
        entries.push_back(e);
      }
    }
    PoseDatabaseWriter writer(*path_, DatabaseHeader{}, entries.size());
    writer.Append(entries);
    writer.Finish();
    db_ = new PoseDatabase(PoseDatabase::Open(*path_));
  }
  static void TearDownTestSuite() {
    delete db_;
    delete path_;
  }

  // Every entry by distance to the query's cells, nearest first (the exact
  // search's answer).
  static std::vector<Neighbor> Nearest(const QueryViews& q) {
    std::vector<Neighbor> all;
    for (uint32_t e = 0; e < db_->size(); ++e) {
      double d2 = 0;
      for (int cam = 0; cam < 2; ++cam) {
        for (int c = 0; c < kNumCells; ++c) {
          const double diff =
              static_cast<double>(db_->cells(cam)[e * kNumCells + c]) - q[cam].cells[c];
          d2 += diff * diff;
        }
      }
      all.push_back({e, static_cast<float>(std::sqrt(d2))});
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const Neighbor& a, const Neighbor& b) { return a.distance < b.distance; });
    return all;
  }

  static double MeanAngle(const std::vector<Neighbor>& nearest, int n, int d) {
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += db_->angles()[nearest[i].entry * kNumDofs + d];
    return sum / n;
  }

  static std::string* path_;
  static PoseDatabase* db_;
};
std::string* LocalRegressionTest::path_ = nullptr;
PoseDatabase* LocalRegressionTest::db_ = nullptr;

TEST_F(LocalRegressionTest, FindsThePoseBetweenTheEntriesWhereTheirMeanCannot) {
  // Off the grid, near a corner of the family (its neighbours lie to one side),
  // where the angles are a linear function of the cells.
  RegressionOptions o;
  o.neighbors = 24;
  o.ridge = 10;
  LocalRegression regression(o);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> corner(0.02, 0.12);
  double regression_error = 0, mean_error = 0;
  for (int t = 0; t < 20; ++t) {
    const double u = corner(rng), v = corner(rng);
    const QueryViews q = ViewsOf(CellsAt(u, v), u, v);
    const std::vector<Neighbor> nearest = Nearest(q);
    const HandPose pose = regression.Predict(*db_, q, nearest);
    for (int d = 0; d < kNumDofs; ++d) {
      regression_error += std::abs(pose.deg[d] - AngleAt(d, u, v));
      mean_error += std::abs(MeanAngle(nearest, o.neighbors, d) - AngleAt(d, u, v));
    }
  }
  regression_error /= 20 * kNumDofs;
  mean_error /= 20 * kNumDofs;
  EXPECT_LT(regression_error, 0.5);  // the cells' rounding to bytes limits it
  EXPECT_GT(mean_error, 4 * regression_error);
}

TEST_F(LocalRegressionTest, AgreesWithADenseRidgeSolve) {
  // The reference: the same ridge regression on the cells and the weighted
  // proportions, centred in floating point and solved by Eigen, from queries
  // with noise (so that no entry is the query).
  RegressionOptions o;
  o.neighbors = 40;
  o.ridge = 3e4;
  LocalRegression regression(o);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(0, 1);
  // The proportions are columns after the cells, x their weight and 255.
  const int columns = kRow + 2 * kNumProportions;
  const double w = 255 * o.proportion_weight;
  for (int t = 0; t < 10; ++t) {
    const double u = uniform(rng), v = uniform(rng);
    auto cells = CellsAt(u, v);
    for (uint8_t& c : cells) c = static_cast<uint8_t>(std::clamp<int>(c + rng() % 21 - 10, 0, 255));
    const QueryViews q = ViewsOf(cells, v, u);  // proportions of another pose
    const std::vector<Neighbor> nearest = Nearest(q);
    const int n = o.neighbors;
    Eigen::MatrixXd x(n, columns), y(n, kNumDofs);
    Eigen::RowVectorXd query(columns);
    for (int cam = 0; cam < 2; ++cam) {
      for (int i = 0; i < n; ++i) {
        for (int c = 0; c < kNumCells; ++c) {
          x(i, cam * kNumCells + c) = db_->cells(cam)[nearest[i].entry * kNumCells + c];
        }
        for (int k = 0; k < kNumProportions; ++k) {
          x(i, kRow + cam * kNumProportions + k) =
              w * db_->proportions(cam)[nearest[i].entry * kNumProportions + k];
        }
      }
      for (int c = 0; c < kNumCells; ++c) query(cam * kNumCells + c) = q[cam].cells[c];
      for (int k = 0; k < kNumProportions; ++k) {
        query(kRow + cam * kNumProportions + k) = w * q[cam].proportions[k];
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < kNumDofs; ++d) y(i, d) = db_->angles()[nearest[i].entry * kNumDofs + d];
    }
    const Eigen::RowVectorXd x_mean = x.colwise().mean(), y_mean = y.colwise().mean();
    const Eigen::MatrixXd xc = x.rowwise() - x_mean, yc = y.rowwise() - y_mean;
    const Eigen::MatrixXd gram = xc * xc.transpose() + o.ridge * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd alpha = gram.ldlt().solve(xc * (query - x_mean).transpose());
    const Eigen::RowVectorXd expected = y_mean + alpha.transpose() * yc;
    const HandPose pose = regression.Predict(*db_, q, nearest);
    for (int d = 0; d < kNumDofs; ++d) {
      const double clamped = std::clamp(expected(d), y.col(d).minCoeff(), y.col(d).maxCoeff());
      EXPECT_NEAR(pose.deg[d], clamped, 1e-6) << "query " << t << ", angle " << d;
    }
  }
}

TEST_F(LocalRegressionTest, NeverLeavesTheNeighboursRange) {
  // Cells unlike any entry's: the linear model would extrapolate far.
  std::array<uint8_t, kRow> cells;
  for (int d = 0; d < kRow; ++d) cells[d] = d % 2 == 0 ? 255 : 0;
  const QueryViews q = ViewsOf(cells, 0.5, 0.5);
  const std::vector<Neighbor> nearest = Nearest(q);
  RegressionOptions o;
  o.neighbors = 30;
  o.ridge = 1;
  const HandPose pose = LocalRegression(o).Predict(*db_, q, nearest);
  for (int d = 0; d < kNumDofs; ++d) {
    float lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < o.neighbors; ++i) {
      lo = std::min(lo, db_->angles()[nearest[i].entry * kNumDofs + d]);
      hi = std::max(hi, db_->angles()[nearest[i].entry * kNumDofs + d]);
    }
    EXPECT_GE(pose.deg[d], lo);
    EXPECT_LE(pose.deg[d], hi);
  }
}

TEST_F(LocalRegressionTest, ALargeRidgeGivesTheNeighboursMean) {
  const QueryViews q = ViewsOf(CellsAt(0.33, 0.71), 0.33, 0.71);
  const std::vector<Neighbor> nearest = Nearest(q);
  RegressionOptions o;
  o.neighbors = 16;
  o.ridge = 1e13;
  const HandPose pose = LocalRegression(o).Predict(*db_, q, nearest);
  for (int d = 0; d < kNumDofs; ++d) EXPECT_NEAR(pose.deg[d], MeanAngle(nearest, 16, d), 1e-3);
}

TEST(RegressionOptions, RefusesNeighboursAndRidgesThatCannotFit) {
  RegressionOptions o;
  EXPECT_NO_THROW(o.Check());
  o.neighbors = 0;  // off
  EXPECT_NO_THROW(o.Check());
  for (int n : {1, -3, LocalRegression::kMaxNeighbors + 1}) {
    o.neighbors = n;
    EXPECT_THROW(o.Check(), InputError) << n;
  }
  o.neighbors = 48;
  for (double r : {0.0, -1.0, double{NAN}}) {
    o.ridge = r;
    EXPECT_THROW(o.Check(), InputError) << r;
  }
  o.ridge = 5e4;
  o.proportion_weight = -1;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace handpose
