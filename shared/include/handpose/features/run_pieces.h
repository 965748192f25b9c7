// The 8-connected pieces of a binary image, found on its runs of set pixels
// rather than pixel by pixel: a hand mask has a few runs a row, so labelling
// them costs a fraction of a per-pixel labelling (cv::connectedComponents),
// and the runs are what the callers fill and measure with anyway.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace handpose {

// Columns [from, to) of row y, all set, with no set pixel just before or after.
struct PixelRun {
  int y = 0;
  int from = 0;
  int to = 0;
  int piece = 0;  // the piece the run belongs to (RunPieces::area's index)
};

struct RunPieces {
  std::vector<PixelRun> runs;  // in raster order
  // Per piece, numbered from 0 in raster order of their first pixel: the
  // number of set pixels.
  std::vector<int> area;
  std::vector<int> parent;  // FindRunPieces's union-find over the runs, kept for reuse

  int count() const { return static_cast<int>(area.size()); }
  // The largest piece; ties go to the lower number (the first in raster
  // order); -1 when there is none.
  int Largest() const;
};

// The pieces of the set pixels (non-zero) of a CV_8UC1 image (any view of a
// larger one), in its coordinates. Pixels touching at a corner are one piece,
// as finger tips touching at a corner are. `out`'s storage is reused.
void FindRunPieces(const cv::Mat& binary, RunPieces* out);

// The runs of set pixels (non-zero) of a CV_8UC1 image (any view of a larger
// one), in raster order and its coordinates, `piece` 0: what FindRunPieces
// starts from, for a caller that needs no pieces. `runs` is cleared first.
void FindRuns(const cv::Mat& binary, std::vector<PixelRun>* runs);

// The bounding box of the set pixels of a CV_8UC1 image, as cv::boundingRect
// gives it (empty when none is set), eight pixels a step.
cv::Rect SetPixelsBox(const cv::Mat& binary);

}  // namespace handpose
