#include "handpose/features/hand_region.h"

#include <algorithm>

#include "handpose/core/error.h"
#include "handpose/features/run_pieces.h"

namespace handpose {

int BorderSides(const cv::Rect& box, cv::Size image_size) {
  if (box.empty()) return 0;
  return (box.x <= 0 ? kBorderLeft : 0) | (box.y <= 0 ? kBorderTop : 0) |
         (box.x + box.width >= image_size.width ? kBorderRight : 0) |
         (box.y + box.height >= image_size.height ? kBorderBottom : 0);
}

HandRegion LargestComponent(const cv::Mat& mask, const cv::Rect& content) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1);
  HandRegion region;
  region.image_size = mask.size();
  if (mask.empty()) return region;
  // The runs' buffers, kept between calls: the matcher calls this per frame.
  thread_local RunPieces pieces;
  const cv::Rect whole({}, mask.size());
  const cv::Rect area = content.empty() ? whole : content & whole;
  FindRunPieces(mask(area), &pieces);
  const int best = pieces.Largest();
  if (best < 0) return region;
  cv::Rect box;
  for (const PixelRun& run : pieces.runs) {
    if (run.piece == best) box |= cv::Rect(run.from, run.y, run.to - run.from, 1) + area.tl();
  }
  region.area = pieces.area[best];
  region.box = box;
  region.offset = box.tl() - cv::Point(1, 1);
  region.mask = cv::Mat::zeros(box.height + 2, box.width + 2, CV_8UC1);
  for (const PixelRun& run : pieces.runs) {
    if (run.piece != best) continue;
    const cv::Point from = cv::Point(run.from, run.y) + area.tl() - region.offset;
    uint8_t* row = region.mask.ptr<uint8_t>(from.y);
    std::fill(row + from.x, row + from.x + (run.to - run.from), 255);
  }
  return region;
}

}  // namespace handpose
