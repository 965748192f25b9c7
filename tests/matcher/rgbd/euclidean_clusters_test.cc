#include "handpose/rgbd/euclidean_clusters.h"

#include <gtest/gtest.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <random>
#include <set>

namespace handpose {
namespace {

using Clusters = std::vector<std::vector<int>>;

// PCL's clusters, the oracle: each as sorted indices, the list in the order
// (size down, then lowest index up) that EuclideanClusters promises.
Clusters PclClusters(const std::vector<Eigen::Vector3f>& points, const EuclideanClusterOptions& o) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) cloud->push_back({p.x(), p.y(), p.z()});
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(o.tolerance_m);
  ec.setMinClusterSize(o.min_points);
  ec.setMaxClusterSize(o.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  Clusters out;
  for (auto& c : found) {
    std::sort(c.indices.begin(), c.indices.end());
    out.push_back(c.indices);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

// Blobs and strands like a sensor's skin points: fingers (lines of points
// 3 mm apart with a little jitter), a palm (a sheet), scattered noise, all in
// a metre-sized box in front of the sensor.
std::vector<Eigen::Vector3f> SensorLikePoints(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::normal_distribution<float> jitter(0, 0.0008f);
  std::vector<Eigen::Vector3f> points;
  for (int blob = 0; blob < 6; ++blob) {
    const Eigen::Vector3f centre(0.4f * u(rng), 0.3f * u(rng), 1.0f + 0.25f * u(rng));
    for (int i = -12; i <= 12; ++i) {  // a sheet, 7.5 cm square
      for (int j = -12; j <= 12; ++j) {
        if (u(rng) > 0.8f) continue;  // the sensor's holes
        points.push_back(centre + Eigen::Vector3f(0.003f * i + jitter(rng),
                                                  0.003f * j + jitter(rng), jitter(rng)));
      }
    }
    const Eigen::Vector3f direction = Eigen::Vector3f(u(rng), u(rng), 0.3f * u(rng)).normalized();
    for (int k = 0; k < 40; ++k) {  // a strand leaving it, with gaps of up to 12 mm
      const float step = 0.003f + (u(rng) > 0.9f ? 0.009f : 0.0f);
      points.push_back(points.back() + step * direction +
                       Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng)));
    }
  }
  for (int i = 0; i < 300; ++i)
    points.emplace_back(0.5f * u(rng), 0.4f * u(rng), 1 + 0.3f * u(rng));
  std::shuffle(points.begin(), points.end(), rng);
  return points;
}

TEST(EuclideanClusters, FindsPclsClustersOnSensorLikeClouds) {
  std::mt19937 rng(11);
  size_t compared = 0;  // clusters
  for (int trial = 0; trial < 6; ++trial) {
    const std::vector<Eigen::Vector3f> points = SensorLikePoints(rng);
    for (const double tolerance : {0.004, 0.009, 0.02}) {
      EuclideanClusterOptions o;
      o.tolerance_m = tolerance;
      o.min_points = trial % 2 == 0 ? 1 : 30;
      o.max_points = trial == 3 ? 500 : 1 << 30;
      const Clusters expected = PclClusters(points, o);
      compared += expected.size();
      EXPECT_EQ(EuclideanClusters(points, o), expected)
          << "trial " << trial << ", tolerance " << tolerance;
    }
  }
  EXPECT_GT(compared, 200u);  // many clusters of every kind were compared
}

TEST(EuclideanClusters, JoinsAcrossCellBordersAndOnlyWithinTheTolerance) {
  EuclideanClusterOptions o;
  o.tolerance_m = 0.01;
  // Points on either side of a cell border (x = 0.01 and 0.02), 9.9 mm apart
  // along each axis and diagonally, join; 10.1 mm apart they do not.
  const float a = 0.0199f;
  const std::vector<Eigen::Vector3f> points = {{a, a, a},
                                               {a + 0.0099f, a, a},
                                               {a, a - 0.0099f, a},
                                               {a, a, a + 0.0099f},
                                               {a + 0.0070f, a + 0.0070f, a},  // 9.9 mm diagonally
                                               {a - 0.0101f, a, a},            // alone
                                               {-0.0050f, -0.0050f, -0.0050f},
                                               {0.0049f, -0.0050f, -0.0050f}};  // across zero
  const Clusters c = EuclideanClusters(points, o);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(c[1], (std::vector<int>{6, 7}));
  EXPECT_EQ(c[2], (std::vector<int>{5}));
}

TEST(EuclideanClusters, LeavesOutNonFinitePointsAndPointsOfSmallClusters) {
  EuclideanClusterOptions o;
  o.tolerance_m = 0.01;
  o.min_points = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> points = {{0, 0, 1}, {nan, 0, 1}, {0.005f, 0, 1}, {1, 1, 1}};
  EXPECT_EQ(EuclideanClusters(points, o), (Clusters{{0, 2}}));
  EXPECT_TRUE(EuclideanClusters({}, o).empty());
}

}  // namespace
}  // namespace handpose
