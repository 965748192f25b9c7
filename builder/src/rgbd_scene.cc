#include "rgbd_scene.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene_effects.h"

namespace handpose::internal {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray o + t d (d.z = 1, so t is the depth) against an axis-aligned ellipsoid.
double HitEllipsoid(const SceneShape& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    Eigen::Vector3d* normal) {
  const Eigen::Vector3d oc = (o - s.centre).cwiseQuotient(s.half);
  const Eigen::Vector3d dd = d.cwiseQuotient(s.half);
  const double a = dd.squaredNorm(), b = 2 * oc.dot(dd), c = oc.squaredNorm() - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0) return kNoHit;
  const Eigen::Vector3d p = o + t * d - s.centre;
  *normal = p.cwiseQuotient(s.half.cwiseProduct(s.half)).normalized();
  return t;
}

// The same against an axis-aligned box (slabs).
double HitBox(const SceneShape& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
              Eigen::Vector3d* normal) {
  double t_near = -kNoHit, t_far = kNoHit;
  int axis = 0;
  for (int k = 0; k < 3; ++k) {
    const double lo = s.centre[k] - s.half[k], hi = s.centre[k] + s.half[k];
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo || o[k] > hi) return kNoHit;
      continue;
    }
    double t0 = (lo - o[k]) / d[k], t1 = (hi - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = k;
    }
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_near <= 0) return kNoHit;
  *normal = Eigen::Vector3d::Zero();
  (*normal)[axis] = d[axis] > 0 ? -1 : 1;
  return t_near;
}

cv::Vec3f RandomColour(cv::RNG& rng) {
  return {rng.uniform(0.05f, 0.9f), rng.uniform(0.05f, 0.9f), rng.uniform(0.05f, 0.9f)};
}

float Luminance(const cv::Vec3f& rgb) { return 0.3f * rgb[0] + 0.59f * rgb[1] + 0.11f * rgb[2]; }

}  // namespace

RgbdScene::RgbdScene(uint64_t seed, bool person, bool objects) {
  cv::RNG rng(seed * 2654435761u + 97);
  wall_z_ = rng.uniform(3.5, 4.5);
  wall_rgb_ = {rng.uniform(0.45f, 0.8f), rng.uniform(0.45f, 0.8f), rng.uniform(0.4f, 0.75f)};
  if (person) {
    // Someone else, standing behind the operator's hand: face and hands are skin
    // of a tone of their own, the clothes any colour.
    const double x = rng.uniform(-0.45, 0.45), z = rng.uniform(2.0, 2.6);
    const cv::Vec3f skin = SkinRgb(rng.uniform(0, 3));
    const cv::Vec3f shirt = RandomColour(rng), trousers = RandomColour(rng);
    shapes_.push_back(
        {SceneShape::kEllipsoid, {x, -0.42, z}, {0.085, 0.11, 0.09}, skin, true, true});
    shapes_.push_back({SceneShape::kEllipsoid, {x, 0.0, z}, {0.19, 0.3, 0.11}, shirt, false, true});
    shapes_.push_back({SceneShape::kBox, {x, 0.6, z}, {0.16, 0.3, 0.1}, trousers, false, true});
    for (const double side : {-1.0, 1.0}) {
      shapes_.push_back({SceneShape::kEllipsoid,
                         {x + side * 0.24, 0.05, z},
                         {0.045, 0.26, 0.05},
                         shirt,
                         false,
                         true});
      shapes_.push_back({SceneShape::kEllipsoid,
                         {x + side * 0.25, 0.36, z},
                         {0.04, 0.08, 0.025},
                         skin,
                         true,
                         true});
    }
  }
  if (objects) {
    // A wooden table (a skin-like hue, as furniture often is), boxes and balls.
    const cv::Vec3f wood(rng.uniform(0.5f, 0.65f), rng.uniform(0.32f, 0.42f),
                         rng.uniform(0.18f, 0.26f));
    shapes_.push_back(
        {SceneShape::kBox, {rng.uniform(-0.4, 0.4), 0.42, 1.9}, {0.6, 0.02, 0.35}, wood, false});
    const int n = rng.uniform(3, 6);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d c(rng.uniform(-0.9, 0.9), rng.uniform(-0.45, 0.35),
                              rng.uniform(1.4, 3.0));
      const double r = rng.uniform(0.06, 0.18);
      // Every other one in a skin-like orange: colour alone cannot tell it from a hand.
      const cv::Vec3f colour = i % 2 == 0
                                   ? cv::Vec3f(rng.uniform(0.7f, 0.9f), rng.uniform(0.45f, 0.6f),
                                               rng.uniform(0.3f, 0.45f))
                                   : RandomColour(rng);
      const SceneShape::Kind kind = i % 3 == 1 ? SceneShape::kEllipsoid : SceneShape::kBox;
      shapes_.push_back({kind, c, {r, r * rng.uniform(0.6, 1.4), r}, colour, false});
    }
  }
}

void RgbdScene::Render(double t, const Eigen::Vector3d& origin, double fx, double fy, double cx,
                       double cy, cv::Size size, const Eigen::Vector3f& light,
                       SceneView* view) const {
  view->rgb.create(size, CV_32FC3);
  view->depth.create(size, CV_32FC1);
  view->albedo.create(size, CV_32FC1);
  // The person sways from side to side; everything else stands still.
  const Eigen::Vector3d sway(0.05 * std::sin(2.1 * t), 0, 0);
  const Eigen::Vector3d l = light.cast<double>().normalized();
  constexpr double kAmbient = 0.35;
  for (int y = 0; y < size.height; ++y) {
    cv::Vec3f* rgb = view->rgb.ptr<cv::Vec3f>(y);
    float* depth = view->depth.ptr<float>(y);
    float* albedo = view->albedo.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      const Eigen::Vector3d d((x - cx) / fx, (y - cy) / fy, 1.0);
      double best = wall_z_ - origin.z();
      Eigen::Vector3d normal(0, 0, -1);
      // The wall: a faint pattern of posters and panels.
      const Eigen::Vector3d wall_point = origin + best * d;
      const float panel = 0.85f + 0.15f * static_cast<float>(std::sin(wall_point.x() * 7) *
                                                             std::sin(wall_point.y() * 5));
      cv::Vec3f colour = wall_rgb_ * panel;
      bool skin = false;
      for (SceneShape s : shapes_) {
        if (s.person) s.centre += sway;
        Eigen::Vector3d n;
        const double hit = s.kind == SceneShape::kEllipsoid ? HitEllipsoid(s, origin, d, &n)
                                                            : HitBox(s, origin, d, &n);
        if (hit < best) {
          best = hit;
          normal = n;
          colour = s.rgb;
          skin = s.skin;
        }
      }
      const double shade = kAmbient + (1 - kAmbient) * std::max(0.0, normal.dot(l));
      rgb[x] = colour * static_cast<float>(shade);
      depth[x] = static_cast<float>(best);
      albedo[x] = skin ? 0.6f : Luminance(colour);
    }
  }
}

void KinectDepthModel(const cv::Mat& albedo, double fx, uint64_t seed, cv::Mat* depth) {
  // Disparity in 1/8 pixel for a 7.5 cm baseline and a 580 px focal length:
  // z = K / d with K = 0.075 * 580 * 8 (metres x steps).
  constexpr double kDisparity = 0.075 * 580 * 8;
  constexpr double kMinAlbedo = 0.06;
  constexpr double kEdgeJump = 0.04;  // metres between neighbours
  const double max_slope = std::tan(80.0 * 3.14159265358979323846 / 180.0);
  cv::RNG rng(seed * 40503 + 11);
  const cv::Mat truth = depth->clone();
  for (int y = 0; y < truth.rows; ++y) {
    float* out = depth->ptr<float>(y);
    for (int x = 0; x < truth.cols; ++x) {
      const float z = truth.at<float>(y, x);
      if (!(z >= kKinectNearM && z <= kKinectFarM) || albedo.at<float>(y, x) < kMinAlbedo) {
        out[x] = 0;
        continue;
      }
      // Slope and edges from the neighbours (the border pixels have none: no depth).
      if (x == 0 || y == 0 || x == truth.cols - 1 || y == truth.rows - 1) {
        out[x] = 0;
        continue;
      }
      const float zl = truth.at<float>(y, x - 1), zr = truth.at<float>(y, x + 1);
      const float zu = truth.at<float>(y - 1, x), zd = truth.at<float>(y + 1, x);
      const double jump =
          std::max({std::abs(zl - z), std::abs(zr - z), std::abs(zu - z), std::abs(zd - z)});
      if (jump > kEdgeJump) {
        if (rng.uniform(0.0, 1.0) < 0.5)
          out[x] = 0;
        else
          out[x] = z;
        if (out[x] == 0) continue;
      } else {
        // The surface's slope against the line of sight, per pixel of image.
        const double gx = 0.5 * (zr - zl) * fx / z, gy = 0.5 * (zd - zu) * fx / z;
        if (std::hypot(gx, gy) > max_slope) {
          out[x] = 0;
          continue;
        }
      }
      const double disparity = std::round(kDisparity / z + rng.gaussian(0.5));
      out[x] = static_cast<float>(kDisparity / std::max(1.0, disparity));
    }
  }
}

cv::Mat RegisterDepth(const cv::Mat& ir_depth, const Eigen::Vector3d& ir_origin, double fx,
                      double fy, double cx, double cy) {
  cv::Mat out = cv::Mat::zeros(ir_depth.size(), CV_32FC1);
  for (int y = 0; y < ir_depth.rows; ++y) {
    for (int x = 0; x < ir_depth.cols; ++x) {
      const float z = ir_depth.at<float>(y, x);
      if (z <= 0) continue;
      const Eigen::Vector3d p =
          ir_origin + Eigen::Vector3d((x - cx) / fx * z, (y - cy) / fy * z, z);
      const int u = static_cast<int>(std::lround(fx * p.x() / p.z() + cx));
      const int v = static_cast<int>(std::lround(fy * p.y() / p.z() + cy));
      if (u < 0 || v < 0 || u >= out.cols || v >= out.rows) continue;
      float& cell = out.at<float>(v, u);
      if (cell == 0 || p.z() < cell) cell = static_cast<float>(p.z());
    }
  }
  return out;
}

}  // namespace handpose::internal
