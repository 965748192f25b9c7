#include "handpose/rgbd/hand_sensor.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "handpose/core/error.h"
#include "handpose/rgbd/euclidean_clusters.h"

namespace handpose {

using Cloud = pcl::PointCloud<pcl::PointXYZRGB>;

// A hand whose palm is within this of one in the last frame is that hand.
constexpr double kSameHandM = 0.12;
// The palm's plane: fitted this many times, each to the points of the disc
// within kPalmPlaneM of the last fit (a palm is flat to about a centimetre).
constexpr int kPalmFits = 3;
constexpr double kPalmPlaneM = 0.01;
// A curled finger's tip is within this of its highest point.
constexpr double kTipSearchM = 0.02;
// A palm candidate's radius is at least this share of the largest one's.
constexpr double kSmallestPalmShare = 0.65;
// An outer contour of fewer points is a speck, not a finger cut off in the image.
constexpr size_t kMinOutlinePoints = 12;
// The palm's disc fills holes up to this (m^2, about 5 x 5 cm): skin missed
// in a highlight, depth missing; a pinch's gap is smaller than the palm anyway.
constexpr double kPalmHoleM2 = 0.0025;
// An outline peak's 3-D position: the cluster point within this of it
// farthest from the palm (a finger pointing partly at the sensor ends nearer
// than the outline shows, and the tip's edge has lost its depth).
constexpr double kPeakRadiusPx = 6;
// Tips nearer than this are one finger's (both sides of a thin finger).
constexpr double kSameTipM = 0.015;
// A tip in front of the palm that ends this near a tip found is that finger,
// bent forwards, not another finger curled.
constexpr double kTipApartM = 0.025;
// A tip is the mean of its finger's points whose reach from the palm is
// within this of the farthest's: about a depth step of a Kinect at arm's
// length (its disparity steps are 3-4 mm at 1-1.1 m).
constexpr double kReachBandM = 0.004;
// Of more than five candidates, the five a hand's fingers can be: round the
// palm's centre in the image they span at most kMostFingerSpan (thumb to
// little finger), and no gap between two but the wrist's is wider than
// kMostFingerGap (the thumb's); the farthest from the palm such set.
constexpr size_t kMostCandidates = 12;
constexpr double kMostFingerSpan = 170 * M_PI / 180;
constexpr double kMostFingerGap = 90 * M_PI / 180;

void HandSensorOptions::Check() const {
  if (!(near_m > 0 && far_m > near_m))
    throw InputError("--near/--far", "the band-pass needs 0 < near < far");
  if (!(voxel_m > 0 && voxel_m < 0.05)) throw InputError("--voxel", "must be in (0, 0.05) m");
  if (!(cluster_tolerance_m > 0) || min_cluster_points < 10 || !(merge_m > 0) || min_vertices < 3 ||
      max_vertices < min_vertices || !(tip_palm_radii > 1) || !(finger_width_m > 0) ||
      !(max_reach_m > 0) || !(curl_height_m > 0) || forget_after_frames < 1 ||
      full_search_every < 1)
    throw InputError("hand sensor options", "out of range");
}

int SensedHand::found_tips() const {
  return static_cast<int>(
      std::count_if(tips.begin(), tips.end(), [](const auto& t) { return t.has_value(); }));
}

namespace {

double Ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// A cluster in the image: its points' pixels, a filled mask of its bounding box.
struct ClusterImage {
  std::vector<Eigen::Vector2d> px;
  cv::Rect box;
  cv::Mat mask;   // CV_8UC1, box-sized: the voxels' gaps closed, fingers apart
  cv::Mat solid;  // the same closed more: the palm whole (for its inscribed circle)
  // The mask's outer contours, image pixels: a finger's base may be lost to
  // the sensor's holes, the finger joined to its hand in 3-D only.
  std::vector<std::vector<Eigen::Vector2d>> outlines;
  bool Inside(const Eigen::Vector2d& p) const {
    const int x = static_cast<int>(std::lround(p.x())) - box.x;
    const int y = static_cast<int>(std::lround(p.y())) - box.y;
    return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uint8_t>(y, x) != 0;
  }
};

// Fills the holes of `mask` up to `max_px` pixels: skin not seen (a highlight,
// a shadow) or depth missing in the palm.
void FillHoles(double max_px, cv::Mat* mask) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask->clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  std::vector<std::vector<cv::Point>> small;
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0 && cv::contourArea(contours[i]) <= max_px)
      small.push_back(contours[i]);
  }
  // One fill for all of them, as the statistical extractor fills its holes.
  if (!small.empty()) cv::drawContours(*mask, small, -1, 255, cv::FILLED);
}

ClusterImage Rasterise(const Cloud& cloud, const std::vector<int>& idx, const RgbdIntrinsics& k) {
  ClusterImage im;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  double mean_z = 0;
  for (const int i : idx) {
    const auto& p = cloud[i];
    const Eigen::Vector2d q(k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy);
    im.px.push_back(q);
    mean_z += p.z / static_cast<double>(idx.size());
    x0 = std::min(x0, q.x()), y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x()), y1 = std::max(y1, q.y());
  }
  constexpr int kMargin = 4;
  im.box = cv::Rect(static_cast<int>(x0) - kMargin, static_cast<int>(y0) - kMargin,
                    static_cast<int>(x1 - x0) + 2 * kMargin + 1,
                    static_cast<int>(y1 - y0) + 2 * kMargin + 1);
  im.mask = cv::Mat::zeros(im.box.size(), CV_8UC1);
  for (const Eigen::Vector2d& q : im.px) {
    im.mask.at<uint8_t>(static_cast<int>(std::lround(q.y())) - im.box.y,
                        static_cast<int>(std::lround(q.x())) - im.box.x) = 255;
  }
  // Voxels are sparser than pixels: close the one-pixel gaps between them
  // (a wider close would fill the gaps between fingers too), and for the palm
  // also the depth's holes.
  cv::morphologyEx(im.mask, im.solid, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  FillHoles(kPalmHoleM2 * std::pow(k.fx / mean_z, 2), &im.solid);
  cv::morphologyEx(im.mask, im.mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(im.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const std::vector<cv::Point>& contour : contours) {
    if (contour.size() < kMinOutlinePoints) continue;  // a speck
    im.outlines.emplace_back();
    for (const cv::Point& q : contour)
      im.outlines.back().push_back({q.x + im.box.x, q.y + im.box.y});
  }
  return im;
}

// The width (metres) of the mask across direction `along` (unit, pixels) at
// `at`, or, when `at` is off the mask, through the nearest mask pixel at most
// `search_px` across: a finger does not point at the palm's centre, so a
// point back from its tip towards the centre may fall beside it.
double WidthAcross(const ClusterImage& im, const Eigen::Vector2d& at, const Eigen::Vector2d& along,
                   double metres_per_px, double search_px) {
  const Eigen::Vector2d across(-along.y(), along.x());
  Eigen::Vector2d start = at;
  for (double s = 1; !im.Inside(start) && s <= search_px; s += 1) {
    const Eigen::Vector2d right = at + s * across, left = at - s * across;
    start = im.Inside(right) ? right : left;
  }
  if (!im.Inside(start)) return 0;
  double width = 1;
  for (const double side : {-1.0, 1.0}) {
    for (double s = 1; s < 200; s += 1, width += 1) {
      if (!im.Inside(start + side * s * across)) break;
    }
  }
  return width * metres_per_px;
}

// OutlinePeaks's for one closed outline and its distances `d`.
void AddPeaks(const std::vector<Eigen::Vector2d>& outline, const std::vector<double>& d, int window,
              double min_px, std::vector<Eigen::Vector2d>* peaks) {
  const int n = static_cast<int>(outline.size());
  for (int i = 0; i < n; ++i) {
    if (d[i] < min_px) continue;
    bool peak = true;
    for (int k = -window; k <= window && peak; ++k) {
      const double other = d[(i + k + n) % n];
      // Ties go to the first of a flat top.
      peak = other < d[i] || (other == d[i] && k >= 0);
    }
    if (peak) peaks->push_back(outline[i]);
  }
}

// The points of the cluster's outlines farthest from the palm locally (each the
// maximum within a finger's breadth of outline either side), beyond `min_px`.
std::vector<Eigen::Vector2d> OutlinePeaks(const ClusterImage& im, const Eigen::Vector2d& palm_px,
                                          double min_px) {
  std::vector<Eigen::Vector2d> peaks;
  for (const std::vector<Eigen::Vector2d>& outline : im.outlines) {
    const int n = static_cast<int>(outline.size());
    std::vector<double> d(n);
    for (int i = 0; i < n; ++i) d[i] = (outline[i] - palm_px).norm();
    // At most half the outline either side: no point is compared with itself.
    const int window = std::min(std::max(3, static_cast<int>(min_px / 3)), (n - 1) / 2);
    AddPeaks(outline, d, window, min_px, &peaks);
  }
  return peaks;
}

double Angle(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  return std::atan2(to.y() - from.y(), to.x() - from.x());
}

// A palm: the centre of a large circle inside the cluster's image, in 3-D from
// the points near it, its normal from the disc's points (least spread).
struct Palm {
  Eigen::Vector3d xyz;
  Eigen::Vector2d px;
  double r_px = 0, r_m = 0, m_per_px = 0;
  Eigen::Vector3d normal;
};

std::optional<Palm> PalmAt(const Cloud& cloud, const std::vector<int>& idx, const ClusterImage& im,
                           const Eigen::Vector2d& px, double r_px, const RgbdIntrinsics& k) {
  // The disc's points: those inside the circle in the image. A thumb or a
  // finger bent towards the sensor is inside it too, in front of the palm, and
  // tilts a plane fitted to them all: fit, keep the points near the plane,
  // fit again.
  std::vector<Eigen::Vector3d> disc;
  std::vector<bool> central;  // within half the radius: the centre's points
  for (size_t i = 0; i < idx.size(); ++i) {
    const double from_centre = (im.px[i] - px).norm();
    if (from_centre > r_px) continue;
    const auto& p = cloud[idx[i]];
    disc.emplace_back(p.x, p.y, p.z);
    central.push_back(from_centre <= 0.5 * r_px);
  }
  if (disc.size() < 10) return std::nullopt;
  std::vector<bool> inlier(disc.size(), true);
  Eigen::Vector3d mean, normal;
  for (int fit = 0; fit < kPalmFits; ++fit) {
    mean.setZero();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    int n = 0;
    for (size_t i = 0; i < disc.size(); ++i) {
      if (!inlier[i]) continue;
      mean += disc[i];
      scatter += disc[i] * disc[i].transpose();
      ++n;
    }
    if (n < 10) return std::nullopt;
    mean /= n;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(scatter / n - mean * mean.transpose());
    normal = pca.eigenvectors().col(0);
    for (size_t i = 0; i < disc.size(); ++i) {
      inlier[i] = std::abs((disc[i] - mean).dot(normal)) < kPalmPlaneM;
    }
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < disc.size(); ++i) {
    if (central[i] && inlier[i]) centre += disc[i], ++n;
  }
  if (n == 0) return std::nullopt;
  Palm palm;
  palm.xyz = centre / n;
  palm.px = px;
  palm.normal = normal;
  if (palm.normal.dot(palm.xyz) > 0) palm.normal = -palm.normal;
  palm.m_per_px = palm.xyz.z() / k.fx;
  palm.r_px = r_px;
  palm.r_m = r_px * palm.m_per_px;
  return palm;
}

// Candidate palm centres: the distance transform's local maxima of at least
// 45% of the largest, largest first, apart by more than their radius. The
// largest alone may lie on a forearm of skin's colour, wider than the palm.
std::vector<std::pair<Eigen::Vector2d, double>> PalmCandidates(const ClusterImage& im) {
  cv::Mat dist, dilated;
  cv::distanceTransform(im.solid, dist, cv::DIST_L2, 5);
  double top = 0;
  cv::minMaxLoc(dist, nullptr, &top);
  cv::dilate(dist, dilated, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  std::vector<std::pair<Eigen::Vector2d, double>> maxima;
  for (int y = 0; y < dist.rows; ++y) {
    for (int x = 0; x < dist.cols; ++x) {
      const float d = dist.at<float>(y, x);
      if (d >= 3 && d >= 0.45 * top && d == dilated.at<float>(y, x))
        maxima.push_back({Eigen::Vector2d(x + im.box.x, y + im.box.y), d});
    }
  }
  std::sort(maxima.begin(), maxima.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::pair<Eigen::Vector2d, double>> apart;
  for (const auto& m : maxima) {
    bool far = true;
    for (const auto& a : apart) far = far && (a.first - m.first).norm() > a.second;
    if (far) apart.push_back(m);
    if (apart.size() == 6) break;
  }
  return apart;
}

}  // namespace

struct HandSensor::Impl {
  // One cluster as a hand, or nullopt when its shape is not one (eq. 12-14).
  static std::optional<SensedHand> Describe(const Cloud& cloud, const std::vector<int>& idx,
                                            const HandSensorOptions& o, const RgbdIntrinsics& k,
                                            const std::vector<SensedHand>& previous);
  template <typename Xyz>
  static int HullVertices(const ClusterImage& im, double merge_m, Xyz xyz);
  // A fingertip found: on the outline, or in front of the palm (a finger
  // curled towards the sensor), whose direction from the palm centre in the
  // image says nothing of which finger it is.
  struct Tip {
    SensedPoint at;
    bool in_front = false;
  };
  template <typename Xyz>
  static std::vector<Tip> Fingertips(const ClusterImage& im, const Palm& palm,
                                     const HandSensorOptions& o, Xyz xyz);
  // At most five of `tips` (farthest from the palm first): a hand's.
  static std::vector<Tip> FiveOfThem(const std::vector<Tip>& tips, const Palm& palm);
  static void Label(const std::vector<Tip>& tips, const SensedPoint& palm, Handedness hand,
                    const SensedHand* previous, SensedHand* out);
};

HandSensor::HandSensor(const HandSensorOptions& options, const RgbdIntrinsics& intrinsics)
    : o_(options), k_(intrinsics), skin_(options.skin) {
  o_.Check();
  k_.Check("RGB-D intrinsics");
}

std::vector<SensedHand> HandSensor::Process(const RgbdFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  timings_ = {};
  if (frame.depth.empty() || frame.bgr.empty()) return {};  // a frame that could not be read
  // 1-2. The point cloud of the registered depth, coloured, band-passed to
  // the workspace as it is made (eq. 1: nine in ten of a room's points are
  // outside it, and a point not made costs nothing): round the hands of the
  // last frame while there are some (the paper's tracking step: the search
  // need not cover the frame), the whole frame every few frames for new hands.
  const Window w = SearchWindow(frame.depth.size());
  Cloud::Ptr band(new Cloud);
  band->reserve(static_cast<size_t>(w.box.area()) / 4);
  const double unit = 1.0 / k_.depth_units_per_m;
  const float near = static_cast<float>(w.near_m), far = static_cast<float>(w.far_m);
  std::vector<double> ray_x(w.box.width);  // x / z of each column
  for (int i = 0; i < w.box.width; ++i) ray_x[i] = (w.box.x + i - k_.cx) / k_.fx;
  for (int y = w.box.y; y < w.box.y + w.box.height; ++y) {
    const uint16_t* d = frame.depth.ptr<uint16_t>(y) + w.box.x;
    const cv::Vec3b* c = frame.bgr.ptr<cv::Vec3b>(y) + w.box.x;
    const double ray_y = (y - k_.cy) / k_.fy;
    for (int i = 0; i < w.box.width; ++i) {
      const float z = static_cast<float>(d[i] * unit);  // no depth (0) is outside the band
      if (z < near || z > far) continue;
      pcl::PointXYZRGB p;
      p.z = z;
      p.x = static_cast<float>(ray_x[i] * z);
      p.y = static_cast<float>(ray_y * z);
      p.b = c[i][0], p.g = c[i][1], p.r = c[i][2];
      band->push_back(p);
    }
  }
  timings_.cloud = Ms(start);
  // 3. The voxel grid (eq. 2-3).
  auto t = std::chrono::steady_clock::now();
  Cloud::Ptr sampled(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  grid.setInputCloud(band);
  const float leaf = static_cast<float>(o_.voxel_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*sampled);
  timings_.filter = Ms(t);
  // 4. Skin.
  t = std::chrono::steady_clock::now();
  Cloud::Ptr skin(new Cloud);
  for (const auto& p : *sampled) {
    if (skin_.IsSkin(p.r, p.g, p.b)) skin->push_back(p);
  }
  timings_.skin = Ms(t);
  // 5. Clusters of skin points (euclidean_clusters.h: PCL's clusters, by a grid).
  t = std::chrono::steady_clock::now();
  std::vector<std::vector<int>> clusters;
  if (skin->size() >= static_cast<size_t>(o_.min_cluster_points)) {
    std::vector<Eigen::Vector3f> xyz(skin->size());
    for (size_t i = 0; i < skin->size(); ++i) xyz[i] = (*skin)[i].getVector3fMap();
    EuclideanClusterOptions eo;
    eo.tolerance_m = o_.cluster_tolerance_m;
    eo.min_points = o_.min_cluster_points;
    clusters = EuclideanClusters(xyz, eo);
  }
  timings_.cluster = Ms(t);
  // 6. The descriptor decides which clusters are hands.
  t = std::chrono::steady_clock::now();
  std::vector<SensedHand> hands;
  std::vector<const std::vector<int>*> hand_clusters;
  for (const std::vector<int>& c : clusters) {
    if (auto h = Impl::Describe(*skin, c, o_, k_, previous_)) {
      hands.push_back(*h);
      hand_clusters.push_back(&c);
    }
  }
  timings_.describe = Ms(t);
  // 7. Tracking, and the skin model learns from the first hand (not from the
  // whole cluster: a sleeve or a forearm of a skin-like colour is in it).
  hands = Track(std::move(hands));
  if (!hands.empty()) {
    lost_frames_ = 0;
    const SensedHand& first = hands.front();
    // The hand reaches as far as its farthest tip; beyond is forearm.
    double reach = 0;
    for (const auto& tip : first.tips) {
      if (tip) reach = std::max(reach, (tip->xyz - first.palm.xyz).norm());
    }
    std::vector<Hsv> colours;
    for (const auto* cluster : hand_clusters) {
      for (const int i : *cluster) {
        const auto& p = (*skin)[i];
        if ((Eigen::Vector3d(p.x, p.y, p.z) - first.palm.xyz).norm() < reach)
          colours.push_back(ToHsv(p.r, p.g, p.b));
      }
    }
    skin_.Learn(colours);
  } else if (++lost_frames_ >= o_.forget_after_frames) {
    skin_.Forget();
    previous_.clear();
  } else if (lost_frames_ > kKeepTracks) {
    previous_.clear();
  }
  timings_.total = Ms(start);
  return hands;
}

std::optional<SensedHand> HandSensor::Impl::Describe(const Cloud& cloud,
                                                     const std::vector<int>& idx,
                                                     const HandSensorOptions& o,
                                                     const RgbdIntrinsics& k,
                                                     const std::vector<SensedHand>& previous) {
  const ClusterImage im = Rasterise(cloud, idx, k);
  auto xyz = [&](int i) {
    const auto& p = cloud[idx[i]];
    return Eigen::Vector3d(p.x, p.y, p.z);
  };
  // The paper's descriptor: the 2-D convex hull of the cluster (depth
  // discarded), neighbouring vertices nearer than merge_m merged (its false
  // vertices), and the rule on their number.
  const int vertices = HullVertices(im, o.merge_m, xyz);
  if (vertices < o.min_vertices || vertices > o.max_vertices) return std::nullopt;
  // The palm (a large inscribed circle: the centroid of eq. 12 moves towards a
  // bare forearm) with the most fingertips round it.
  std::optional<Palm> palm;
  std::vector<Tip> tips;
  double largest_r_px = 0;  // of the candidates of a hand's size
  for (const auto& [px, r_px] : PalmCandidates(im)) {
    const auto candidate = PalmAt(cloud, idx, im, px, r_px, k);
    // A hand is 0.1-0.3 m across: a face or a table is not.
    if (!candidate || candidate->r_m < 0.015 || candidate->r_m > 0.07) continue;
    // A circle much smaller than the largest sits between the fingers' bases,
    // and the palm seen from there has the fingertips in the wrong order round it.
    largest_r_px = std::max(largest_r_px, r_px);
    if (r_px < kSmallestPalmShare * largest_r_px) continue;
    std::vector<Tip> found = Fingertips(im, *candidate, o, xyz);
    if (!palm || found.size() > tips.size()) palm = candidate, tips = std::move(found);
  }
  if (!palm) return std::nullopt;
  SensedHand h;
  h.points = static_cast<int>(idx.size());
  h.hull_vertices = vertices;
  h.palm = {palm->xyz, palm->px};
  h.palm_radius_m = palm->r_m;
  h.normal = palm->normal;
  // The last frame's hand here, if any: it keeps its labels with fewer tips.
  const SensedHand* before = nullptr;
  for (const SensedHand& p : previous) {
    const double d = (p.palm.xyz - palm->xyz).norm();
    if (d < kSameHandM && (before == nullptr || d < (before->palm.xyz - palm->xyz).norm()))
      before = &p;
  }
  // A new hand shows at least four fingers (the paper starts from an open
  // hand); a tracked one may drop to three.
  if (tips.size() < (before != nullptr ? 3u : 4u)) return std::nullopt;
  Label(tips, h.palm, o.hand, before, &h);
  return h;
}

template <typename Xyz>
int HandSensor::Impl::HullVertices(const ClusterImage& im, double merge_m, Xyz xyz) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr flat(new pcl::PointCloud<pcl::PointXYZ>);
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& q : im.px) {
    flat->push_back({static_cast<float>(q.x()), static_cast<float>(q.y()), 0.0f});
    mid += q / static_cast<double>(im.px.size());
  }
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(2);
  hull.setInputCloud(flat);
  pcl::PointCloud<pcl::PointXYZ> hull_points;
  hull.reconstruct(hull_points);
  pcl::PointIndices hull_idx;
  hull.getHullPointIndices(hull_idx);
  if (hull_idx.indices.size() < 3) return 0;
  // In order round the cluster, then runs of vertices nearer than merge_m as one.
  std::vector<int> order = hull_idx.indices;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return Angle(mid, im.px[a]) < Angle(mid, im.px[b]); });
  std::vector<int> firsts;
  for (const int i : order) {
    if (firsts.empty() || (xyz(i) - xyz(firsts.back())).norm() >= merge_m) firsts.push_back(i);
  }
  int n = static_cast<int>(firsts.size());
  if (n > 1 && (xyz(order.back()) - xyz(firsts.front())).norm() < merge_m) --n;
  return n;
}

// The tip of the finger whose point farthest from the palm is `far`: the mean
// of that finger's points (within kSameTipM) reaching nearly as far. The
// farthest point alone is also the one whose depth noise put it farthest: a
// thumb pointing at the sensor ended a depth step or two nearer than it is.
template <typename Xyz>
SensedPoint FarthestMean(int far, const Palm& palm, const ClusterImage& im, Xyz xyz) {
  const Eigen::Vector3d p = xyz(far);
  const double reach = (p - palm.xyz).norm();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector2d px_sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (size_t j = 0; j < im.px.size(); ++j) {
    const Eigen::Vector3d q = xyz(static_cast<int>(j));
    if ((q - p).norm() < kSameTipM && (q - palm.xyz).norm() > reach - kReachBandM) {
      sum += q;
      px_sum += im.px[j];
      ++n;
    }
  }
  return {sum / n, px_sum / n};
}

template <typename Xyz>
std::vector<HandSensor::Impl::Tip> HandSensor::Impl::Fingertips(const ClusterImage& im,
                                                                const Palm& palm,
                                                                const HandSensorOptions& o,
                                                                Xyz xyz) {
  // The hull finds a finger only when its tip sticks out of the hull of the
  // others (an index shorter than the middle finger and the thumb often does
  // not), so the candidates are the peaks of the outline's distance from the
  // palm; each must be far from the palm, within a hand's reach, and end
  // something finger-wide.
  std::vector<Tip> tips;
  for (const Eigen::Vector2d& peak : OutlinePeaks(im, palm.px, o.tip_palm_radii * palm.r_px)) {
    // The cluster point near the outline's peak farthest from the palm carries
    // its 3-D position.
    int nearest = -1;
    double best_reach = 0;
    for (size_t i = 0; i < im.px.size(); ++i) {
      if ((im.px[i] - peak).squaredNorm() > kPeakRadiusPx * kPeakRadiusPx) continue;
      const double r = (xyz(static_cast<int>(i)) - palm.xyz).norm();
      if (r > best_reach) best_reach = r, nearest = static_cast<int>(i);
    }
    if (nearest < 0) continue;
    const Eigen::Vector3d p = xyz(nearest);
    const double reach = (p - palm.xyz).norm();
    if (reach < o.tip_palm_radii * palm.r_m || reach > o.max_reach_m) continue;
    // The finger's width below its tip, at two places between the tip and the
    // palm's circle (a short thumb has little finger outside the palm).
    const Eigen::Vector2d towards_palm = (palm.px - peak).normalized();
    const double free_m = ((peak - palm.px).norm() - palm.r_px) * palm.m_per_px;
    bool finger = free_m > 0.006;
    for (const double share : {0.35, 0.7}) {
      const double back_m = std::min(share * free_m, share * 0.036);
      const double width =
          WidthAcross(im, peak + back_m / palm.m_per_px * towards_palm, towards_palm, palm.m_per_px,
                      0.5 * o.finger_width_m / palm.m_per_px);
      finger = finger && width > 0 && width <= o.finger_width_m;
    }
    if (finger) tips.push_back({FarthestMean(nearest, palm, im, xyz), false});
  }
  // A finger curled towards the sensor ends inside the outline, in front of
  // the palm: its tip is a peak of the height above the palm's plane (the
  // highest points first, none within 20 mm of a higher one or of a tip found).
  std::vector<std::pair<double, int>> high;
  for (size_t i = 0; i < im.px.size(); ++i) {
    const Eigen::Vector3d d = xyz(static_cast<int>(i)) - palm.xyz;
    const double h = d.dot(palm.normal);
    if (h > o.curl_height_m && d.norm() < o.max_reach_m) high.push_back({h, static_cast<int>(i)});
  }
  std::sort(high.begin(), high.end(), std::greater<>());
  std::vector<Eigen::Vector3d> taken;
  for (const Tip& t : tips) taken.push_back(t.at.xyz);
  for (const auto& [h, i] : high) {
    const Eigen::Vector3d p = xyz(i);
    bool apart = true;
    for (const Eigen::Vector3d& q : taken) apart = apart && (q - p).norm() > 0.02;
    taken.push_back(p);  // a lower point near it is the same finger
    if (!apart) continue;
    // The highest point of a finger that also points sideways (a thumb
    // towards the sensor and out) is short of its tip: the tip is the point
    // of that finger, out of the palm's plane, farthest from the palm.
    int tip = i;
    for (const auto& [h2, j] : high) {
      if ((xyz(j) - p).norm() < kTipSearchM &&
          (xyz(j) - palm.xyz).norm() > (xyz(tip) - palm.xyz).norm())
        tip = j;
    }
    // Moved out to a tip found: a finger bent forwards, not curled.
    const bool new_finger = std::none_of(tips.begin(), tips.end(), [&](const Tip& t) {
      return (t.at.xyz - xyz(tip)).norm() < kTipApartM;
    });
    if (new_finger) tips.push_back({FarthestMean(tip, palm, im, xyz), true});
  }
  // Farthest first: a tip near a farther one is that finger again (a curled
  // finger's tip moved out to its end, both sides of a thin finger's outline),
  // and of more than five the wrist's corners came in.
  std::sort(tips.begin(), tips.end(), [&](const Tip& a, const Tip& b) {
    return (a.at.xyz - palm.xyz).norm() > (b.at.xyz - palm.xyz).norm();
  });
  std::vector<Tip> apart;
  for (const Tip& t : tips) {
    const bool alone = std::none_of(apart.begin(), apart.end(), [&](const Tip& a) {
      return (a.at.xyz - t.at.xyz).norm() < kSameTipM;
    });
    if (alone) apart.push_back(t);
  }
  return FiveOfThem(apart, palm);
}

std::vector<HandSensor::Impl::Tip> HandSensor::Impl::FiveOfThem(const std::vector<Tip>& tips,
                                                                const Palm& palm) {
  if (tips.size() <= kNumFingers) return tips;
  // Those in front of the palm were looked for; of the outline's the farthest
  // from the palm that a hand's fingers can span, round the palm's centre in
  // the image: a forearm's end (a sleeve of a skin-like colour) or the
  // wrist's corners lie across the wrist's gap from the fingers.
  std::vector<Tip> chosen, outline;
  for (const Tip& t : tips)
    (t.in_front && chosen.size() < kNumFingers ? chosen : outline).push_back(t);
  outline.resize(std::min<size_t>(outline.size(), kMostCandidates));
  const int want = kNumFingers - static_cast<int>(chosen.size());
  if (want == 0) return chosen;
  const int n = static_cast<int>(outline.size());
  int best_mask = (1 << want) - 1;  // none spans little enough: the farthest
  double best_reach = -1;
  for (int mask = 0; mask < (1 << n); ++mask) {
    if (__builtin_popcount(mask) != want) continue;
    std::vector<double> angles;
    double reach = 0;
    for (int i = 0; i < n; ++i) {
      if (!(mask & (1 << i))) continue;
      angles.push_back(Angle(palm.px, outline[i].at.px));
      reach += (outline[i].at.xyz - palm.xyz).norm();
    }
    std::sort(angles.begin(), angles.end());
    std::vector<double> gaps = {angles.front() + 2 * M_PI - angles.back()};
    for (size_t i = 1; i < angles.size(); ++i) gaps.push_back(angles[i] - angles[i - 1]);
    std::sort(gaps.begin(), gaps.end(), std::greater<>());
    // The widest gap is the wrist's; the next is at most the thumb's.
    const bool hand_like =
        2 * M_PI - gaps[0] <= kMostFingerSpan && (gaps.size() < 2 || gaps[1] <= kMostFingerGap);
    if (hand_like && reach > best_reach) best_reach = reach, best_mask = mask;
  }
  for (int i = 0; i < n; ++i) {
    if (best_mask & (1 << i)) chosen.push_back(outline[i]);
  }
  return chosen;
}

void HandSensor::Impl::Label(const std::vector<Tip>& tips, const SensedPoint& palm, Handedness hand,
                             const SensedHand* previous, SensedHand* out) {
  // Round the palm the fingers come in order with the wrist in the widest gap;
  // for a right hand with its palm to the sensor the thumb is at the end of
  // increasing image angle, for a left hand at the other. Only the outline's
  // tips have a direction that tells: a tip in front of the palm (a thumb
  // curled across it) may lie anywhere round its centre, even in the wrist's
  // gap. Those come after the others, at the thumb's end.
  std::vector<std::pair<double, int>> by_angle;
  for (int i = 0; i < static_cast<int>(tips.size()); ++i) {
    if (!tips[i].in_front) by_angle.push_back({Angle(palm.px, tips[i].at.px), i});
  }
  std::sort(by_angle.begin(), by_angle.end());
  const int on_outline = static_cast<int>(by_angle.size());
  int after_gap = 0;
  double widest = -1;
  for (int i = 0; i < on_outline; ++i) {
    const double next = i + 1 < on_outline ? by_angle[i + 1].first : by_angle[0].first + 2 * M_PI;
    if (next - by_angle[i].first > widest)
      widest = next - by_angle[i].first, after_gap = (i + 1) % on_outline;
  }
  std::vector<SensedPoint> ordered;  // little ... thumb, then those in front
  for (int i = 0; i < on_outline; ++i) {
    ordered.push_back(tips[by_angle[(after_gap + i) % on_outline].second].at);
  }
  if (hand == Handedness::kLeft) std::reverse(ordered.begin(), ordered.end());
  for (const Tip& t : tips) {
    if (t.in_front) ordered.push_back(t.at);
  }
  const int n = static_cast<int>(ordered.size());

  // Tracked: the labels that move the tips least from where each was last
  // seen, relative to the palm, the outline's tips in finger order (fingers do
  // not cross), those in front taking any; a label never seen costs a fixed 3 cm.
  if (previous != nullptr) {
    double best = 1e18;
    std::array<int, kNumFingers> labels, best_labels{};
    std::iota(labels.begin(), labels.end(), 0);
    do {  // tips i < n take labels[i]
      bool in_order = true;
      for (int i = 0; i + 1 < on_outline; ++i) in_order = in_order && labels[i] > labels[i + 1];
      if (!in_order) continue;
      double cost = 0;
      for (int i = 0; i < n; ++i) {
        const auto& was = previous->last_seen[labels[i]];
        cost += was ? ((ordered[i].xyz - palm.xyz) - *was).norm() : 0.03;
      }
      if (cost < best) best = cost, best_labels = labels;
    } while (std::next_permutation(labels.begin(), labels.end()));
    if (best / n < 0.04) {
      for (int i = 0; i < n; ++i) out->tips[best_labels[i]] = ordered[i];
      return;
    }
  }
  // Untracked, the paper's semantics: with fingers missing, the thumb stands
  // apart (thumb-index is the widest gap), so it is there when the last gap is
  // the widest.
  std::vector<double> gaps;
  for (int i = 0; i + 1 < n; ++i) gaps.push_back((ordered[i + 1].xyz - ordered[i].xyz).norm());
  const bool thumb_found = n == 5 || std::max_element(gaps.begin(), gaps.end()) == gaps.end() - 1;
  for (int i = 0; i < n; ++i) {
    const int from_thumb = n - 1 - i + (thumb_found ? 0 : 1);
    out->tips[std::min(from_thumb, kNumFingers - 1)] = ordered[i];
  }
}

HandSensor::Window HandSensor::SearchWindow(cv::Size size) {
  Window w{cv::Rect(0, 0, size.width, size.height), o_.near_m, o_.far_m};
  if (previous_.empty() || ++frames_since_search_ >= o_.full_search_every) {
    frames_since_search_ = 0;
    return w;
  }
  cv::Rect box;
  double near = o_.far_m, far = o_.near_m;
  for (const SensedHand& h : previous_) {
    // A hand reaches 0.2 m from its palm; it moves a little between frames.
    const int r = static_cast<int>(0.22 * k_.fx / h.palm.xyz.z());
    const cv::Rect around(static_cast<int>(h.palm.px.x()) - r, static_cast<int>(h.palm.px.y()) - r,
                          2 * r + 1, 2 * r + 1);
    box = box.area() == 0 ? around : (box | around);
    near = std::min(near, h.palm.xyz.z() - 0.2);
    far = std::max(far, h.palm.xyz.z() + 0.2);
  }
  w.box = box & w.box;
  w.near_m = std::max(o_.near_m, near);
  w.far_m = std::min(o_.far_m, far);
  if (w.box.area() == 0 || w.far_m <= w.near_m)
    return {cv::Rect(0, 0, size.width, size.height), o_.near_m, o_.far_m};
  return w;
}

std::vector<SensedHand> HandSensor::Track(std::vector<SensedHand> hands) {
  std::vector<bool> used(previous_.size(), false);
  for (SensedHand& h : hands) {
    // The nearest of the last frame's hands not taken yet is this one.
    const SensedHand* before = nullptr;
    double best = kSameHandM;
    for (size_t j = 0; j < previous_.size(); ++j) {
      const double d = (previous_[j].palm.xyz - h.palm.xyz).norm();
      if (!used[j] && d < best) best = d, before = &previous_[j];
    }
    if (before != nullptr) used[before - previous_.data()] = true;
    for (int f = 0; f < kNumFingers; ++f) {
      if (h.tips[f]) {
        h.last_seen[f] = h.tips[f]->xyz - h.palm.xyz;
      } else if (before != nullptr) {
        h.last_seen[f] = before->last_seen[f];
      }
    }
    h.track = before != nullptr ? before->track : next_track_++;
    h.confidence = h.found_tips() / 5.0 * (before != nullptr ? 1.0 : 0.8);
  }
  if (hands.empty()) return hands;  // the last hands stay for the next frames
  std::sort(hands.begin(), hands.end(),
            [](const SensedHand& a, const SensedHand& b) { return a.track < b.track; });
  previous_ = hands;
  return hands;
}

}  // namespace handpose
