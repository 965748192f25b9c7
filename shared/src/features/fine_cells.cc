#include "handpose/features/fine_cells.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/features/run_pieces.h"

namespace handpose {
namespace {

// Adds to `cells` the length of [from, to) (pixels of one row) inside each
// cell, the cells' edges at `edges` (grid + 1 of them, increasing).
void AddRun(float from, float to, const std::vector<float>& edges, float* cells) {
  const int grid = static_cast<int>(edges.size()) - 1;
  // The first cell whose right edge is past `from`.
  int j = static_cast<int>(std::upper_bound(edges.begin() + 1, edges.end() - 1, from) -
                           (edges.begin() + 1));
  for (; j < grid && edges[j] < to; ++j) {
    cells[j] += std::min(to, edges[j + 1]) - std::max(from, edges[j]);
  }
}

}  // namespace

void FineCells(const cv::Mat& upright, const cv::Rect& cutout, int grid, std::vector<float>* out) {
  HANDPOSE_CHECK(grid > 0 && !cutout.empty() && upright.type() == CV_8UC1);
  // An area average: each cell is the share of its rectangle of the cutout
  // (a grid-th of its width and height, in fractions of pixels) that set
  // pixels cover. A row's runs of set pixels go into the cells they cross,
  // then the row into the rows of cells it overlaps: for a cutout a hundred
  // pixels wide this is several times quicker than cv::resize with
  // INTER_AREA, which takes every pixel through its weights.
  thread_local std::vector<float> columns, row_cells;
  thread_local std::vector<PixelRun> runs;
  const float cell_w = static_cast<float>(cutout.width) / grid;
  const float cell_h = static_cast<float>(cutout.height) / grid;
  columns.resize(grid + 1);
  for (int j = 0; j <= grid; ++j) columns[j] = static_cast<float>(j) * cell_w;
  columns[grid] = static_cast<float>(cutout.width);  // exact, whatever the rounding
  out->assign(static_cast<size_t>(grid) * grid, 0.0f);
  row_cells.resize(grid);
  FindRuns(upright(cutout), &runs);
  for (size_t r = 0; r < runs.size();) {
    const int y = runs[r].y;
    std::fill(row_cells.begin(), row_cells.end(), 0.0f);
    for (; r < runs.size() && runs[r].y == y; ++r) {
      AddRun(static_cast<float>(runs[r].from), static_cast<float>(runs[r].to), columns,
             row_cells.data());
    }
    // The rows of cells that pixel row [y, y + 1) overlaps, with its share of
    // each; from the one before the quotient's, which rounding may overshoot.
    const float top = static_cast<float>(y), bottom = top + 1;
    for (int i = std::clamp(static_cast<int>(top / cell_h) - 1, 0, grid - 1); i < grid; ++i) {
      const float cell_top = static_cast<float>(i) * cell_h;
      if (cell_top >= bottom) break;
      const float cell_bottom =
          i + 1 == grid ? static_cast<float>(cutout.height) : cell_top + cell_h;
      const float share = std::min(bottom, cell_bottom) - std::max(top, cell_top);
      if (share <= 0) continue;
      float* cells = out->data() + static_cast<size_t>(i) * grid;
      for (int j = 0; j < grid; ++j) cells[j] += share * row_cells[j];
    }
  }
  const float per_area = 1.0f / (cell_w * cell_h);
  for (float& v : *out) v = std::min(v * per_area, 1.0f);
}

}  // namespace handpose
