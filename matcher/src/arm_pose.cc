#include "handpose/matcher/arm_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kMaxHalfWidth = 80;     // pixels: a cross-section wider than this is no arm
constexpr double kSampleStep = 1.0;      // pixels between samples across the arm
constexpr int kDirectionLag = 8;         // the direction from the centre this many steps back
constexpr int kMaxSteps = 2000;          // a trace longer than this has lost the arm
constexpr int kMaxMisses = 10;           // steps without a whole cross-section that end a trace
constexpr double kMinAdvance = 0.25;     // pixels a new centre must lie ahead of the last
constexpr size_t kTurnSpan = 20;         // centres over which the line must keep its way
constexpr double kEntryReach = 1.5;      // the entry's first direction from pixels this many
                                         // times the entry's width round it
constexpr double kMinCrossing = 0.26;    // sin 15 degrees: flatter crossings are ill-conditioned
constexpr double kMaxRayGap = 0.02;      // metres between the two rays of a true match
constexpr int kMinLinePoints = 20;       // centres a camera must trace
constexpr int kMinForearmPoints = 10;    // triangulated points the forearm's axis needs
constexpr int kMinUpperArmPoints = 8;    // and the upper arm's
constexpr double kWristMargin = 0.02;    // forearm points start this far from the wrist (metres)
constexpr double kForearmShare = 0.8;    // and end at this share of the forearm's length
constexpr double kElbowMargin = 0.04;    // upper-arm points start this far past the elbow
constexpr double kHandReach = 1.0;       // the wrist within this many forearm lengths of the
                                         // line's end: a hand is shorter than a forearm
constexpr double kStraightScale = 0.01;  // metres of rms off the axis that cost 1/e confidence

cv::Mat LargestComponent(const cv::Mat& mask) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0, best_area = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) > best_area) {
      best = i;
      best_area = stats.at<int>(i, cv::CC_STAT_AREA);
    }
  }
  return best == 0 ? cv::Mat() : labels == best;
}

// Where the arm enters: the middle of the longest run of foreground along the
// image border, and the direction into the image there.
bool BorderEntry(const cv::Mat& mask, Eigen::Vector2d* point, Eigen::Vector2d* inward) {
  const int w = mask.cols, h = mask.rows;
  struct Pixel {
    int x, y;
    Eigen::Vector2d in;
  };
  std::vector<Pixel> border;  // clockwise from the top-left corner
  for (int x = 0; x < w; ++x) border.push_back({x, 0, {0, 1}});
  for (int y = 1; y < h; ++y) border.push_back({w - 1, y, {-1, 0}});
  for (int x = w - 2; x >= 0; --x) border.push_back({x, h - 1, {0, -1}});
  for (int y = h - 2; y > 0; --y) border.push_back({0, y, {1, 0}});
  size_t best_start = 0, best_length = 0;
  for (size_t i = 0; i < border.size();) {
    if (mask.at<uint8_t>(border[i].y, border[i].x) == 0) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < border.size() && mask.at<uint8_t>(border[j].y, border[j].x) != 0) ++j;
    if (j - i > best_length) {
      best_start = i;
      best_length = j - i;
    }
    i = j;
  }
  if (best_length == 0) return false;
  const Pixel& middle = border[best_start + best_length / 2];
  *point = Eigen::Vector2d(middle.x, middle.y);
  // The arm's direction there: the principal axis of its pixels round the entry
  // (an arm entering at a slant is not along the border's normal), from a half
  // disc longer than the arm is wide.
  const int reach = static_cast<int>(std::ceil(kEntryReach * best_length));
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> near;
  for (int y = std::max(0, middle.y - reach); y <= std::min(h - 1, middle.y + reach); ++y) {
    for (int x = std::max(0, middle.x - reach); x <= std::min(w - 1, middle.x + reach); ++x) {
      const Eigen::Vector2d q(x, y);
      if (mask.at<uint8_t>(y, x) == 0 || (q - *point).norm() > reach) continue;
      near.push_back(q);
      mean += q;
    }
  }
  mean /= static_cast<double>(near.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : near) covariance += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  *inward = solver.eigenvectors().col(1);
  if (inward->dot(middle.in) < 0) *inward = -*inward;
  return true;
}

// The mask at p, bilinear, 0..1; false outside the image.
bool Sample(const cv::Mat& mask, const Eigen::Vector2d& p, double* value) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  if (x < 0 || y < 0 || x + 1 >= mask.cols || y + 1 >= mask.rows) return false;
  const double fx = p.x() - x, fy = p.y() - y;
  const double top = (1 - fx) * mask.at<uint8_t>(y, x) + fx * mask.at<uint8_t>(y, x + 1);
  const double bottom = (1 - fx) * mask.at<uint8_t>(y + 1, x) + fx * mask.at<uint8_t>(y + 1, x + 1);
  *value = ((1 - fy) * top + fy * bottom) / 255.0;
  return true;
}

// The arm's extent across `normal` through p: the half-level crossings s1 < s2
// (pixels along normal from p) of the foreground run at or next to p. False
// when there is none, it is clipped by the border or it is too wide.
bool CrossSection(const cv::Mat& mask, const Eigen::Vector2d& p, const Eigen::Vector2d& normal,
                  double* s1, double* s2) {
  double v = 0;
  double start = 0;
  bool inside = false;
  for (double s = 0; s <= 3 && !inside; s += kSampleStep) {  // at p, or just beside it
    for (const double sign : {1.0, -1.0}) {
      if (Sample(mask, p + sign * s * normal, &v) && v > 0.5) {
        start = sign * s;
        inside = true;
        break;
      }
    }
  }
  if (!inside) return false;
  const auto edge = [&](double direction, double* at) {
    double previous = 1;
    for (double s = start; std::abs(s - start) <= 2 * kMaxHalfWidth; s += direction * kSampleStep) {
      if (!Sample(mask, p + s * normal, &v)) return false;  // clipped by the border
      if (v <= 0.5) {
        // Linear between the last sample above the half level and this one.
        const double t = (previous - 0.5) / (previous - v);
        *at = s - direction * kSampleStep * (1 - t);
        return true;
      }
      previous = v;
    }
    return false;
  };
  return edge(-1, s1) && edge(1, s2) && (*s2 - *s1) <= 2 * kMaxHalfWidth;
}

// The cross-section through p across *along turned by 0 or +/- kTurnDeg,
// whichever is narrowest: across a tube the perpendicular one is (it is the
// inscribed circle's diameter), so a trace follows the arm round the elbow.
// *along becomes the chosen direction.
bool NarrowestSection(const cv::Mat& mask, const Eigen::Vector2d& p, Eigen::Vector2d* along,
                      double* s1, double* s2) {
  constexpr double kTurn = 15 * 3.14159265358979323846 / 180;
  bool any = false;
  double best_width = 0;
  const Eigen::Vector2d straight = *along;
  for (const double turn : {0.0, -kTurn, kTurn}) {
    const Eigen::Vector2d d = Eigen::Rotation2Dd(turn) * straight;
    double a = 0, b = 0;
    if (!CrossSection(mask, p, Eigen::Vector2d(-d.y(), d.x()), &a, &b)) continue;
    if (any && b - a >= best_width) continue;
    any = true;
    best_width = b - a;
    *s1 = a;
    *s2 = b;
    *along = d;
  }
  return any;
}

Eigen::Matrix3d Intrinsics(const PinholeCamera& c) {
  Eigen::Matrix3d k;
  k << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  return k;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// The closest approach of two rays (centre, unit direction): the midpoint,
// and the gap between the rays.
Eigen::Vector3d Midpoint(const std::array<Eigen::Vector3d, 2>& centre,
                         const std::array<Eigen::Vector3d, 2>& ray, double* gap) {
  // Minimise |c0 + a r0 - c1 - b r1|.
  const Eigen::Vector3d w = centre[0] - centre[1];
  const double b = ray[0].dot(ray[1]), d = ray[0].dot(w), e = ray[1].dot(w);
  const double denominator = std::max(1e-12, 1 - b * b);
  const double a = (b * e - d) / denominator, c = (e - b * d) / denominator;
  const Eigen::Vector3d p0 = centre[0] + a * ray[0], p1 = centre[1] + c * ray[1];
  *gap = (p0 - p1).norm();
  return 0.5 * (p0 + p1);
}

// The principal axis of points (unit) and their centroid; the rms distance of
// the points from that axis.
Eigen::Vector3d PrincipalAxis(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* mean,
                              double* rms) {
  *mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) *mean += p;
  *mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) covariance += (p - *mean) * (p - *mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d axis = solver.eigenvectors().col(2);  // the largest eigenvalue
  const double off = std::max(0.0, solver.eigenvalues()(0) + solver.eigenvalues()(1));
  *rms = std::sqrt(off / static_cast<double>(points.size()));
  return axis;
}

}  // namespace

void ArmOptions::Check() const {
  if (!(forearm_length > 0.1 && forearm_length < 0.5)) {
    throw InputError("--forearm-length", "must be between 0.1 and 0.5 metres");
  }
  if (!(wrist_stop > 0 && wrist_stop < forearm_length) || !(smoothing >= 0 && smoothing < 0.05) ||
      !(wrist_offset >= 0 && wrist_offset < 0.3) ||
      !(upper_arm_span > 0.02 && upper_arm_span < 0.5)) {
    throw InputError("arm options",
                     "out of range (wrist stop below the forearm's length, smoothing < 0.05 m, "
                     "wrist offset 0..0.3, upper-arm span 0.02..0.5 m)");
  }
}

CentreLine TraceCentreLine(const cv::Mat& mask) {
  CentreLine line;
  const cv::Mat arm = LargestComponent(mask);
  Eigen::Vector2d p, direction;
  if (arm.empty() || !BorderEntry(arm, &p, &direction)) return line;
  p += 2 * direction;
  int misses = 0;
  for (int step = 0; step < kMaxSteps; ++step) {
    double s1 = 0, s2 = 0;
    Eigen::Vector2d along = direction;
    if (!NarrowestSection(arm, p, &along, &s1, &s2)) {
      // Clipped by the border where the arm enters, a gap, or past the fingertips.
      if (++misses > kMaxMisses && !line.centres.empty()) break;
      p += direction;
      if (!Sample(arm, p, &s1)) break;  // left the image
      continue;
    }
    const Eigen::Vector2d normal(-along.y(), along.x());
    const Eigen::Vector2d centre = p + 0.5 * (s1 + s2) * normal;
    // A centre that does not advance is the trace turning back at a fingertip,
    // and so is one that has not gone on the way the line came (the trace
    // rounding the top of a fist).
    if (!line.centres.empty() && (centre - line.centres.back()).dot(direction) < kMinAdvance) {
      if (++misses > kMaxMisses) break;
      p += direction;
      continue;
    }
    if (const size_t n = line.centres.size(); n >= 2 * kTurnSpan) {
      const Eigen::Vector2d before = line.centres[n - kTurnSpan] - line.centres[n - 2 * kTurnSpan];
      if ((centre - line.centres[n - kTurnSpan]).dot(before.normalized()) < kTurnSpan / 4.0) break;
    }
    misses = 0;
    line.centres.push_back(centre);
    line.radii.push_back(0.5 * (s2 - s1));
    // The way on: the narrowest section's, steadied by the line's own over the
    // last few centres.
    const size_t n = line.centres.size();
    Eigen::Vector2d way = along;
    if (n > kDirectionLag) way += (centre - line.centres[n - 1 - kDirectionLag]).normalized();
    if (way.norm() > 1e-6) direction = way.normalized();
    p = centre + direction;
  }
  return line;
}

ArmEstimator::ArmEstimator(const CameraRig& cameras, cv::Size frame_size, const ArmOptions& options)
    : options_(options) {
  options_.Check();
  for (int k = 0; k < 2; ++k) {
    cameras_[k] = Scaled(cameras.cameras[k],
                         static_cast<double>(frame_size.width) / cameras.cameras[k].width);
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Isometry3d hand_from_camera = cameras_[k].camera_from_hand.inverse();
    centre_[k] = hand_from_camera.translation();
    ray_from_pixel_[k] = hand_from_camera.linear() * Intrinsics(cameras_[k]).inverse();
  }
  // Camera 1 -> camera 0: x0 = R x1 + t; E = [t]x R; F = K0^-T E K1^-1.
  const Eigen::Isometry3d zero_from_one =
      cameras_[0].camera_from_hand * cameras_[1].camera_from_hand.inverse();
  const Eigen::Matrix3d essential = Skew(zero_from_one.translation()) * zero_from_one.linear();
  fundamental_ =
      Intrinsics(cameras_[0]).inverse().transpose() * essential * Intrinsics(cameras_[1]).inverse();
}

std::vector<ArmEstimator::Section> ArmEstimator::Triangulate(
    const std::array<CentreLine, 2>& lines) const {
  const CentreLine& zero = lines[0];
  const CentreLine& one = lines[1];  // the reference
  std::vector<Section> sections;
  double from = 0;  // matches advance along camera 0's line, as along camera 1's
  for (size_t i = 0; i < one.centres.size(); ++i) {
    Eigen::Vector3d l = fundamental_ * one.centres[i].homogeneous();
    l /= std::max(1e-12, l.head<2>().norm());
    const auto distance = [&](size_t j) { return l.dot(zero.centres[j].homogeneous()); };
    for (size_t j = static_cast<size_t>(from); j + 1 < zero.centres.size(); ++j) {
      const double d0 = distance(j), d1 = distance(j + 1);
      if ((d0 > 0) == (d1 > 0) && d1 != 0) continue;
      const Eigen::Vector2d segment = (zero.centres[j + 1] - zero.centres[j]).normalized();
      if (std::abs(segment.dot(l.head<2>())) < kMinCrossing) break;  // along the epipolar line
      const double t = d0 / (d0 - d1);
      const Eigen::Vector2d x0 = zero.centres[j] + t * (zero.centres[j + 1] - zero.centres[j]);
      double gap = 0;
      const std::array<Eigen::Vector2d, 2> x{x0, one.centres[i]};
      std::array<Eigen::Vector3d, 2> ray;
      for (int k = 0; k < 2; ++k) ray[k] = (ray_from_pixel_[k] * x[k].homogeneous()).normalized();
      const Eigen::Vector3d point = Midpoint(centre_, ray, &gap);
      if (gap > kMaxRayGap) break;
      const double r0_px = zero.radii[j] + t * (zero.radii[j + 1] - zero.radii[j]);
      const double depth0 = (cameras_[0].camera_from_hand * point).z();
      const double depth1 = (cameras_[1].camera_from_hand * point).z();
      if (depth0 <= 0 || depth1 <= 0) break;
      const double r0 = r0_px * depth0 / cameras_[0].fx,
                   r1 = one.radii[i] * depth1 / cameras_[1].fx;
      sections.push_back({point, r0 * r1, 0, static_cast<int>(i)});
      from = j;
      break;
    }
  }
  // The arc along the centre line, over a lightly smoothed copy (the points
  // zigzag by their triangulation noise, which would lengthen it).
  constexpr int kHalf = 3;
  const int n = static_cast<int>(sections.size());
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d smooth = Eigen::Vector3d::Zero();
    int count = 0;
    for (int k = std::max(0, i - kHalf); k <= std::min(n - 1, i + kHalf); ++k, ++count)
      smooth += sections[k].point;
    smooth /= count;
    sections[i].arc = i == 0 ? 0 : sections[i - 1].arc + (smooth - previous).norm();
    previous = smooth;
  }
  return sections;
}

ArmEstimate ArmEstimator::Estimate(const std::array<cv::Mat, 2>& masks) const {
  ArmEstimate e;
  std::array<CentreLine, 2> lines;
  for (int k = 0; k < 2; ++k) {
    if (masks[k].empty()) {
      e.note = fmt::format("camera {}: no mask", k);
      return e;
    }
    lines[k] = TraceCentreLine(masks[k]);
    if (static_cast<int>(lines[k].centres.size()) < kMinLinePoints) {
      e.note = fmt::format("camera {}: no arm enters the image", k);
      return e;
    }
  }
  const std::vector<Section> s = Triangulate(lines);
  e.points = static_cast<int>(s.size());
  if (e.points < kMinForearmPoints) {
    e.note = "the two centre lines do not match along their epipolar lines";
    return e;
  }
  // The wrist: the least cross-section (a running median, so that one bad
  // section at the elbow's bend is no minimum), searching towards the hand
  // until it has not fallen for options_.wrist_stop. The search starts within
  // a forearm's length of the line's end (the fingertips), which leaves the
  // elbow's bend out of it.
  const auto smoothed = [&](size_t i) {
    std::vector<double> near;
    for (size_t k = 0; k < s.size(); ++k) {
      if (std::abs(s[k].arc - s[i].arc) <= options_.smoothing) near.push_back(s[k].area);
    }
    std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
    return near[near.size() / 2];
  };
  size_t wrist = 0;
  while (wrist + 1 < s.size() &&
         (s[wrist].point - s.back().point).norm() > kHandReach * options_.forearm_length) {
    ++wrist;
  }
  double least = smoothed(wrist);
  bool stopped = false;
  for (size_t i = wrist + 1; i < s.size() && !stopped; ++i) {
    const double area = smoothed(i);
    if (area < least) {
      least = area;
      wrist = i;
    }
    stopped = s[i].arc - s[wrist].arc >= options_.wrist_stop;
  }
  if (!stopped) {
    e.note = "the arm's cross-section does not widen again past its least: no hand in view";
    return e;
  }
  const double length = options_.forearm_length;
  std::vector<Eigen::Vector3d> forearm;
  size_t first_forearm = wrist;
  for (size_t i = wrist; i-- > 0;) {
    const double from_wrist = (s[i].point - s[wrist].point).norm();
    if (from_wrist > kForearmShare * length) break;
    first_forearm = i;
    if (from_wrist >= kWristMargin) forearm.push_back(s[i].point);
  }
  if (static_cast<int>(forearm.size()) < kMinForearmPoints) {
    e.note = "too little of the forearm is seen by both cameras";
    return e;
  }
  Eigen::Vector3d mean;
  double rms = 0;
  Eigen::Vector3d axis = PrincipalAxis(forearm, &mean, &rms);
  if (axis.dot(mean - s[wrist].point) < 0) axis = -axis;  // towards the elbow
  e.wrist = mean + ((s[wrist].point - mean).dot(axis) - options_.wrist_offset * length) * axis;
  e.wrist_vector = axis;
  e.elbow = e.wrist + length * axis;
  // The upper arm: the points beyond the elbow, before the line leaves it.
  std::vector<Eigen::Vector3d> upper;
  for (size_t i = first_forearm; i-- > 0;) {
    const double from_elbow = (s[i].point - e.elbow).norm();
    if (from_elbow > kElbowMargin + options_.upper_arm_span) break;
    const bool past_elbow = (s[i].point - e.wrist).dot(axis) > length;
    if (past_elbow && from_elbow >= kElbowMargin) upper.push_back(s[i].point);
  }
  if (static_cast<int>(upper.size()) >= kMinUpperArmPoints) {
    Eigen::Vector3d upper_mean;
    double upper_rms = 0;
    Eigen::Vector3d upper_axis = PrincipalAxis(upper, &upper_mean, &upper_rms);
    if (upper_axis.dot(upper_mean - e.elbow) < 0) upper_axis = -upper_axis;
    e.elbow_vector = upper_axis;
  }
  const double matched = static_cast<double>(wrist + 1) / (s[wrist].reference + 1);
  e.confidence = std::min(1.0, matched) * std::exp(-rms / kStraightScale);
  e.found = true;
  return e;
}

}  // namespace handpose
