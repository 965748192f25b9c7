#include "handpose/features/forearm.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ranges>
#include <vector>

#include "byte_scan.h"
#include "handpose/core/error.h"
#include "handpose/features/outer_border.h"

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Index along `seq` (which starts at S or E, off the border) where the straight
// forearm edge ends: the first point whose local slopes deviate by more than the
// threshold. When the whole side is straight, its last usable point.
size_t FindEdgeEnd(const std::vector<cv::Point>& seq, const ForearmOptions& o) {
  const int k = o.slope_step, w = o.slope_window;
  const int n = static_cast<int>(seq.size());
  if (n < 2 * (k + w) + 2) return n > 0 ? n - 1 : 0;
  // Unwrapped chord directions: theta[i] belongs to point i, for k <= i < n - k,
  // each unwrapped against the one before; computed as the window reaches
  // them, since the edge usually ends long before the sequence does.
  thread_local std::vector<double> theta;
  theta.resize(n);
  int computed = k;  // theta[k, computed) are known
  const auto upto = [&](int last) {
    for (; computed <= last; ++computed) {
      const int i = computed;
      const cv::Point d = seq[i + k] - seq[i - k];
      double a = std::atan2(static_cast<double>(d.y), static_cast<double>(d.x));
      if (i > k) {
        const double previous = theta[i - 1];
        while (a - previous > kPi) a -= 2 * kPi;
        while (a - previous < -kPi) a += 2 * kPi;
      }
      theta[i] = a;
    }
  };
  const double threshold = o.slope_std_threshold_deg * kPi / 180.0;
  const double count = 2 * w + 1;
  double sum = 0, sum2 = 0;
  upto(k + 2 * w);
  for (int i = k; i < k + 2 * w + 1; ++i) {
    sum += theta[i];
    sum2 += theta[i] * theta[i];
  }
  for (int i = k + w;; ++i) {
    const double mean = sum / count;
    const double var = std::max(0.0, sum2 / count - mean * mean);
    if (std::sqrt(var) > threshold) return i;
    if (i + w + 1 >= n - k) return i;
    upto(i + w + 1);
    sum += theta[i + w + 1] - theta[i - w];
    sum2 += theta[i + w + 1] * theta[i + w + 1] - theta[i - w] * theta[i - w];
  }
}

cv::Point2d Unit(cv::Point2d v) {
  const double n = std::hypot(v.x, v.y);
  return n > 0 ? v / n : cv::Point2d(0, 0);
}

}  // namespace

void ForearmOptions::Check() const {
  if (slope_step < 1 || slope_window < 1 || !(slope_std_threshold_deg > 0) || min_edge_points < 2) {
    throw InputError("forearm options",
                     "need steps and windows >= 1, a threshold > 0 and at "
                     "least 2 edge points");
  }
}

ForearmInclination EstimateForearmInclination(const HandRegion& region,
                                              const ForearmOptions& options) {
  ForearmInclination out;
  if (region.empty()) return out;
  thread_local std::vector<cv::Point> p;  // the outline, kept between calls
  TraceOuterBorder(region.mask, region.offset, &p);
  if (p.empty()) return out;
  const int n = static_cast<int>(p.size());

  // The longest cyclic run of contour points on the image border: the forearm's cut.
  int start = -1;
  for (int i = 0; i < n; ++i) {
    if (!region.OnImageBorder(p[i])) {
      start = i;
      break;
    }
  }
  if (start < 0) return out;  // all on the border: nothing to measure
  int best_begin = -1, best_len = 0, run_begin = -1, run_len = 0;
  for (int step = 1; step <= n; ++step) {
    const int i = (start + step) % n;
    if (region.OnImageBorder(p[i])) {
      if (run_len == 0) run_begin = i;
      ++run_len;
      if (run_len > best_len) {
        best_len = run_len;
        best_begin = run_begin;
      }
    } else {
      run_len = 0;
    }
  }
  if (best_len == 0) return out;
  out.found = true;

  // Walk from S forwards and from E backwards, each at most half of the rest.
  const int half = (n - best_len) / 2;
  std::vector<cv::Point> from_s(half), from_e(half);
  for (int i = 0; i < half; ++i) {
    from_s[i] = p[(best_begin + best_len + i) % n];
    from_e[i] = p[((best_begin - 1 - i) % n + n) % n];
  }
  const cv::Point run_mid = p[(best_begin + best_len / 2) % n];
  out.s = p[(best_begin + best_len) % n];
  out.e = p[((best_begin - 1) % n + n) % n];
  const cv::Point2d mid(run_mid);
  const auto border_normal = [&]() -> cv::Point2d {
    const cv::Size sz = region.image_size;
    if (run_mid.y >= sz.height - 1) return {0, -1};
    if (run_mid.y <= 0) return {0, 1};
    if (run_mid.x <= 0) return {1, 0};
    return {-1, 0};
  };
  if (half < 2 * options.min_edge_points) {
    // Too little outline to measure: the forearm is taken as perpendicular to its border.
    out.s_end = out.s;
    out.e_end = out.e;
    out.direction = border_normal();
    out.angle_deg = std::atan2(out.direction.x, -out.direction.y) * 180.0 / kPi;
    out.wrist_point = mid;
    return out;
  }

  // 1. Where the slopes start to vary on each side. Where one outline runs on
  //    straight into the hand (the little-finger edge often does) its end comes
  //    late, so both sides are first cut to the shorter one.
  const size_t cap = std::min(FindEdgeEnd(from_s, options), FindEdgeEnd(from_e, options));
  // 2. A least-squares line through each side up to there; then each side is
  //    followed on while it stays within 1.5 px of its line. This places the end
  //    of the straight edge to a pixel, the same whichever way the arm is turned
  //    (the deviation window alone stops some pixels early, by an amount that
  //    depends on the angle).
  struct Edge {
    cv::Point2d direction;
    size_t end;
  };
  const auto follow = [&](const std::vector<cv::Point>& seq) {
    const auto fit = [&](size_t last) {
      cv::Vec4f line;
      cv::fitLine(std::vector<cv::Point>(seq.begin(), seq.begin() + last + 1), line, cv::DIST_L2, 0,
                  0.01, 0.01);
      cv::Point2d d(line[0], line[1]);
      if (d.dot(cv::Point2d(seq[last] - seq[0])) < 0) d = -d;
      return std::pair{d, cv::Point2d(line[2], line[3])};
    };
    const auto [d, on_line] = fit(std::max<size_t>(cap, 2));
    size_t end = std::max<size_t>(cap, 2);
    while (end + 1 < seq.size()) {
      const cv::Point2d q = cv::Point2d(seq[end + 1]) - on_line;
      if (std::abs(q.x * d.y - q.y * d.x) > 1.5) break;
      ++end;
    }
    return Edge{fit(end).first, end};
  };
  const Edge edge_s = follow(from_s);
  const Edge edge_e = follow(from_e);
  out.direction = Unit(edge_s.direction + edge_e.direction);
  if (out.direction == cv::Point2d(0, 0)) out.direction = border_normal();
  out.angle_deg = std::atan2(out.direction.x, -out.direction.y) * 180.0 / kPi;

  // 3. The wrist is where the first of the two straight edges ends, measured
  //    along the forearm; S' and E' are the last edge points before that level.
  const auto level = [&](cv::Point q) { return (cv::Point2d(q) - mid).dot(out.direction); };
  const double wrist_level = std::min(level(from_s[edge_s.end]), level(from_e[edge_e.end]));
  const auto last_below = [&](const std::vector<cv::Point>& seq, size_t end) {
    size_t i = 0;
    while (i < end && level(seq[i + 1]) <= wrist_level) ++i;
    return seq[i];
  };
  out.s_end = last_below(from_s, edge_s.end);
  out.e_end = last_below(from_e, edge_e.end);
  out.wrist_point = mid + wrist_level * out.direction;
  return out;
}

HandRegion CutAtWrist(const ForearmInclination& forearm, const HandRegion& region) {
  if (!forearm.found) return region;
  const cv::Point2d d = forearm.direction;
  const cv::Point2d w = forearm.wrist_point - cv::Point2d(region.offset);
  const cv::Mat& mask = region.mask;
  const int cols = mask.cols;
  // Per row, the columns on the hand side, [from, to). Along a row the test
  // (x - w.x) * d.x + (y - w.y) * d.y < 0 (forearm side) changes once at most
  // (x * d.x is monotonic in x, and so is its rounding), so the forearm side
  // is a run from one end, found by bisection with the same test.
  thread_local std::vector<cv::Vec2i> hand_side;  // the fit asks this thousands of times a frame
  hand_side.resize(mask.rows);
  const auto columns = std::views::iota(0, cols);
  HandRegion hand;
  hand.image_size = region.image_size;
  int left = cols, right = -1, top = -1, bottom = -1;
  for (int y = 0; y < mask.rows; ++y) {
    const double base = (y - w.y) * d.y - w.x * d.x;
    const auto forearm_side = [&](int x) { return base + x * d.x < 0; };
    int from = 0, to = cols;
    if (d.x >= 0) {
      from = *std::ranges::partition_point(columns, forearm_side);
    } else {
      to = *std::ranges::partition_point(columns, std::not_fn(forearm_side));
    }
    hand_side[y] = {from, to};
    const uint8_t* row = mask.ptr<uint8_t>(y);
    int count = 0;
    for (int x = from; x < to; ++x) count += row[x] != 0;
    if (count == 0) continue;
    hand.area += count;
    if (top < 0) top = y;
    bottom = y;
    // The row's first and last set pixels (it has some).
    left = std::min(left, FindSetByte(row, from, to));
    right = std::max(right, FindLastSetByte(row, to));
  }
  if (hand.area == 0) return hand;
  // The hand side cropped to its pixels with a border of background, inside the region's mask.
  const cv::Rect kept(left, top, right - left + 1, bottom - top + 1);
  const cv::Rect padded = (kept + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect({}, mask.size());
  hand.mask = cv::Mat::zeros(padded.size(), CV_8UC1);
  for (int y = padded.y; y < padded.br().y; ++y) {
    const int from = std::max(hand_side[y][0], padded.x),
              to = std::min(hand_side[y][1], padded.br().x);
    if (to > from) {
      std::copy(mask.ptr<uint8_t>(y) + from, mask.ptr<uint8_t>(y) + to,
                hand.mask.ptr<uint8_t>(y - padded.y) + (from - padded.x));
    }
  }
  hand.offset = region.offset + padded.tl();
  hand.box = kept + region.offset;
  return hand;
}

}  // namespace handpose
