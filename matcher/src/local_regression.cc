#include "handpose/matcher/local_regression.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "handpose/core/error.h"
#include "handpose/core/vector_clones.h"

namespace handpose {
namespace {

constexpr int kRowBytes = 2 * kNumCells;             // a neighbour's two cameras' cells
constexpr int kProportionRow = 2 * kNumProportions;  // and their proportions

// The products of the cells in `row` with those of each of n rows from `rows`
// (kRowBytes apart), exact: at most 128 x 255 x 255 a product. A function
// for all n rather than a product, as a cloned function's call costs about as
// much as a product.
HANDPOSE_VECTOR_CLONES
void CellProducts(const uint8_t* row, const uint8_t* rows, int n, int64_t* out) {
  for (int j = 0; j < n; ++j) {
    const uint8_t* other = rows + static_cast<size_t>(j) * kRowBytes;
    int32_t sum = 0;
    for (int d = 0; d < kRowBytes; ++d) sum += int32_t{row[d]} * int32_t{other[d]};
    out[j] = sum;
  }
}

// a . b over n elements, in eight lanes added in a fixed order: vectorised
// or not, the same bits (the lanes do not depend on each other).
[[gnu::always_inline]] inline double Dot(const double* __restrict a, const double* __restrict b,
                                         int n) {
  double lanes[8] = {};
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    for (int l = 0; l < 8; ++l) lanes[l] += a[k + l] * b[k + l];
  }
  double sum = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) +
               ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  for (; k < n; ++k) sum += a[k] * b[k];
  return sum;
}

// gram (n x n) += the products of n rows' values in `count` columns (each
// `stride` apart): gram[i][j] += c[i] c[j] for each column c, in column order,
// so that vectorised or not the same bits.
HANDPOSE_VECTOR_CLONES
void AddOuterProducts(int n, int stride, const double* __restrict columns, int count,
                      double* __restrict gram) {
  for (int i = 0; i < n; ++i) {
    double* row = gram + static_cast<size_t>(i) * n;
    for (int k = 0; k < count; ++k) {
      const double* column = columns + static_cast<size_t>(k) * stride;
      const double a = column[i];
      for (int j = 0; j < n; ++j) row[j] += a * column[j];
    }
  }
}

// a x = b for a positive definite n x n matrix a (row-major), by Cholesky in
// place: a's lower triangle becomes the factor L, b the solution; `column`
// has room for n. Outer-product order: each step updates the rows below by
// the factor's new column, loops whose elements do not depend on each other
// (vectorised, the same bits), where a dot product an element would wait on
// the one before.
HANDPOSE_VECTOR_CLONES
void CholeskySolve(int n, double* __restrict a, double* __restrict b, double* __restrict column) {
  for (int k = 0; k < n; ++k) {
    double* pivot_row = a + static_cast<size_t>(k) * n;
    const double pivot = std::sqrt(pivot_row[k]);
    pivot_row[k] = pivot;
    for (int i = k + 1; i < n; ++i) {
      double& l = a[static_cast<size_t>(i) * n + k];
      l /= pivot;
      column[i] = l;
    }
    for (int i = k + 1; i < n; ++i) {
      double* row = a + static_cast<size_t>(i) * n;
      const double l = column[i];
      for (int j = k + 1; j <= i; ++j) row[j] -= l * column[j];
    }
  }
  // L y = b, then L^T x = y (by rows of L: b[k] -= L[i][k] x[i]).
  for (int i = 0; i < n; ++i) {
    const double* row = a + static_cast<size_t>(i) * n;
    b[i] = (b[i] - Dot(row, b, i)) / row[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* row = a + static_cast<size_t>(i) * n;
    b[i] /= row[i];
    for (int k = 0; k < i; ++k) b[k] -= row[k] * b[i];
  }
}

}  // namespace

void RegressionOptions::Check() const {
  if (neighbors != 0 && (neighbors < 2 || neighbors > LocalRegression::kMaxNeighbors)) {
    throw InputError("--regression", "must be 0 (off) or from 2 to " +
                                         std::to_string(LocalRegression::kMaxNeighbors));
  }
  if (!(ridge > 0 && std::isfinite(ridge))) {
    throw InputError("--regression-ridge", "must be positive");
  }
  if (!(proportion_weight >= 0 && std::isfinite(proportion_weight))) {
    throw InputError("--regression-proportions", "must not be negative");
  }
}

LocalRegression::LocalRegression(const RegressionOptions& options) : options_(options) {
  options_.Check();
}

HandPose LocalRegression::Predict(const PoseDatabase& db, const QueryViews& query,
                                  std::span<const Neighbor> nearest) {
  const int n = static_cast<int>(std::min<size_t>(nearest.size(), options_.neighbors));
  HandPose pose;
  if (n < 1) return pose;
  Gather(db, query, nearest, n);
  CentredProducts(query, n);
  AddProportionProducts(n);
  Solve(n);
  // The angles' mean over the neighbours plus the fitted model's move from
  // it: sum_i alpha_i (y_i - mean), within the neighbours' range.
  double alpha_sum = 0;
  for (int i = 0; i < n; ++i) alpha_sum += rhs_[i];
  std::array<double, kNumDofs> mean{}, moved{};
  std::array<float, kNumDofs> lo, hi;
  lo.fill(INFINITY);
  hi.fill(-INFINITY);
  for (int i = 0; i < n; ++i) {
    const float* y = db.angles() + static_cast<size_t>(nearest[i].entry) * kNumDofs;
    for (int d = 0; d < kNumDofs; ++d) {
      mean[d] += y[d];
      moved[d] += rhs_[i] * y[d];
      lo[d] = std::min(lo[d], y[d]);
      hi[d] = std::max(hi[d], y[d]);
    }
  }
  for (int d = 0; d < kNumDofs; ++d) {
    mean[d] /= n;
    pose.deg[d] =
        std::clamp(mean[d] + moved[d] - mean[d] * alpha_sum, double{lo[d]}, double{hi[d]});
  }
  return pose;
}

void LocalRegression::Gather(const PoseDatabase& db, const QueryViews& query,
                             std::span<const Neighbor> nearest, int n) {
  cells_.resize(static_cast<size_t>(n) * kRowBytes);
  for (int i = 0; i < n; ++i) {
    // The angles are read last; the search did not touch them.
    const float* angles = db.angles() + static_cast<size_t>(nearest[i].entry) * kNumDofs;
    __builtin_prefetch(angles);
    __builtin_prefetch(angles + kNumDofs - 1);
    for (int cam = 0; cam < 2; ++cam) {
      std::memcpy(&cells_[static_cast<size_t>(i) * kRowBytes + cam * kNumCells],
                  db.cells(cam) + static_cast<size_t>(nearest[i].entry) * kNumCells, kNumCells);
    }
  }
  // The proportions, weighted: a column each, a row a neighbour and the
  // query's last.
  const double weight = 255 * options_.proportion_weight;
  proportions_.resize(static_cast<size_t>(n + 1) * kProportionRow);
  for (int i = 0; i <= n; ++i) {
    for (int cam = 0; cam < 2; ++cam) {
      const float* p =
          i < n ? db.proportions(cam) + static_cast<size_t>(nearest[i].entry) * kNumProportions
                : query[cam].proportions.data();
      for (int k = 0; k < kNumProportions; ++k) {
        proportions_[static_cast<size_t>(cam * kNumProportions + k) * (n + 1) + i] = weight * p[k];
      }
    }
  }
}

void LocalRegression::CentredProducts(const QueryViews& query, int n) {
  // The raw products are integers (CellProducts); centring on the neighbours'
  // mean m is algebra on them: (x_i - m).(x_j - m) = x_i.x_j - s_i/n - s_j/n
  // + t/n^2, with s_i the sum of row i's products and t their total, and
  // (x_i - m).(q - m) = x_i.q - s_i/n - u/n + t/n^2, with u the sum of x_i.q.
  uint8_t q[kRowBytes];
  for (int cam = 0; cam < 2; ++cam) {
    std::copy(query[cam].cells.begin(), query[cam].cells.end(), q + cam * kNumCells);
  }
  // Row n of products_ is the query's.
  products_.resize(static_cast<size_t>(n + 1) * n);
  for (int i = 0; i < n; ++i) {  // the lower triangle, then mirrored
    CellProducts(&cells_[static_cast<size_t>(i) * kRowBytes], cells_.data(), i + 1,
                 &products_[i * n]);
    for (int j = 0; j < i; ++j) products_[j * n + i] = products_[i * n + j];
  }
  const int64_t* with_query = &products_[static_cast<size_t>(n) * n];
  CellProducts(q, cells_.data(), n, &products_[static_cast<size_t>(n) * n]);
  row_mean_.resize(n);
  int64_t total = 0, query_total = 0;
  for (int i = 0; i < n; ++i) {
    int64_t s = 0;
    for (int j = 0; j < n; ++j) s += products_[i * n + j];
    row_mean_[i] = static_cast<double>(s) / n;
    total += s;
    query_total += with_query[i];
  }
  const double mean_mean = static_cast<double>(total) / (static_cast<double>(n) * n);
  const double query_mean = static_cast<double>(query_total) / n;
  gram_.resize(static_cast<size_t>(n) * n);
  rhs_.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      gram_[i * n + j] =
          static_cast<double>(products_[i * n + j]) - row_mean_[i] - row_mean_[j] + mean_mean;
    }
    gram_[i * n + i] += options_.ridge;
    rhs_[i] = static_cast<double>(with_query[i]) - row_mean_[i] - query_mean + mean_mean;
  }
}

void LocalRegression::AddProportionProducts(int n) {
  // Centred on the neighbours' mean, as the cells.
  if (options_.proportion_weight == 0) return;
  const int stride = n + 1;
  for (int k = 0; k < kProportionRow; ++k) {
    double* column = &proportions_[static_cast<size_t>(k) * stride];
    double mean = 0;
    for (int i = 0; i < n; ++i) mean += column[i];
    mean /= n;
    for (int i = 0; i <= n; ++i) column[i] -= mean;
  }
  AddOuterProducts(n, stride, proportions_.data(), kProportionRow, gram_.data());
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kProportionRow; ++k) {
      rhs_[i] += proportions_[k * stride + i] * proportions_[k * stride + n];
    }
  }
}

void LocalRegression::Solve(int n) {
  column_.resize(n);
  CholeskySolve(n, gram_.data(), rhs_.data(), column_.data());
}

}  // namespace handpose
