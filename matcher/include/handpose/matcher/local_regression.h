// The pose at a query between the database's entries (issue 13): a ridge
// regression of the nearest entries' angles on their cells, fitted on those
// entries and evaluated at the query's cells. A blend of the nearest entries
// can only average poses the database holds; near a pose the angles change
// smoothly with the cells, so a local linear model moves the estimate along
// the directions in which the neighbours' cells and angles vary together
// (locally weighted regression, as in Cleveland's loess, with a ridge because
// a few dozen entries do not determine 128 cells' coefficients). The views'
// proportions are regressors too.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "handpose/database/pose_database.h"
#include "handpose/hand/hand_pose.h"
#include "handpose/matcher/pose_search.h"

namespace handpose {

struct RegressionOptions {
  // The nearest entries the regression is fitted on (0: off, the blend of the
  // --k best alone). On the tuning seed's synergy set, with the cells alone,
  // 32, 48 and 64 took the finger error 8.45 -> 8.17, 8.08 and 8.04; with the
  // proportions 48 and 64 gave 7.89 and 7.83. The cost grows as the square.
  int neighbors = 48;
  // The ridge, in squared cell units (a cell is 0..255): larger stays nearer
  // the neighbours' mean pose. Tuning seed, 48 entries, the cells alone: 3e4
  // 8.09, 5e4 8.08, 1e5 8.12, 3e5 8.29 (with the proportions 3e4 to 8e4 gave
  // 7.89 to 7.92).
  double ridge = 5e4;
  // The weight of the views' proportions (tall, top-heavy, right-biased:
  // paper section 3.2) as regressors beside the cells: a unit of a proportion
  // counts as this many cells' whole range (255); 0: the cells alone. They
  // are measured on the mask's pixels, which the 8x8 cells round off. Tuning
  // seed, 48 entries: 0 8.08, 8 7.90, 12 7.89, 16 7.90, 24 7.92.
  double proportion_weight = 12;
  void Check() const;  // throws InputError
};

class LocalRegression {
 public:
  static constexpr int kMaxNeighbors = 256;

  explicit LocalRegression(const RegressionOptions& options);

  // The angles at the query's cells (both cameras'), from `nearest` (best
  // first; the first options.neighbors of them, or all when fewer). Each
  // angle stays within the range the neighbours hold for it: the model
  // interpolates between them and never extrapolates past them.
  HandPose Predict(const PoseDatabase& db, const QueryViews& query,
                   std::span<const Neighbor> nearest);

 private:
  // Into cells_ and proportions_: the first n neighbours' and the query's.
  void Gather(const PoseDatabase& db, const QueryViews& query, std::span<const Neighbor> nearest,
              int n);
  // Into gram_ and rhs_: the neighbours' centred cells' products with each
  // other, plus the ridge on the diagonal, and with the query's centred cells.
  void CentredProducts(const QueryViews& query, int n);
  // Into gram_ and rhs_: the same products of the centred, weighted
  // proportions_.
  void AddProportionProducts(int n);
  // gram_ x alpha = rhs_, by Cholesky in place (gram_ becomes its factor).
  void Solve(int n);

  RegressionOptions options_;
  // Per neighbour, its two cameras' cells in a row of 2 x kNumCells bytes.
  std::vector<uint8_t> cells_;
  // The cells' products: n x n between the neighbours, then a row of theirs
  // with the query's.
  std::vector<int64_t> products_;
  std::vector<double> row_mean_;  // per neighbour, its row of products' mean
  // Both cameras' proportions x the weight, a column each of a row per
  // neighbour and then the query's.
  std::vector<double> proportions_;
  // n x n, row-major: the system's matrix, then its Cholesky factor (lower).
  std::vector<double> gram_;
  std::vector<double> rhs_;     // the right-hand side, then the solution
  std::vector<double> column_;  // Solve's: the factor's column of a step
};

}  // namespace handpose
