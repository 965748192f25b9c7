// Euclidean clusters of a point set (Gil et al. 2014, section 3.3): the
// connected components of the graph that joins every two points nearer than a
// tolerance, which is what pcl::EuclideanClusterExtraction finds by a k-d tree
// radius search from every point. Here the points go into a hash grid of cells
// one tolerance wide, so a point's neighbours are in its own cell or the 26
// round it, and each cell into its eight octants, whose points are all within
// the tolerance of each other: an octant is one piece, and two octants need
// one pair of points within the tolerance, not every pair compared. The same
// clusters at a fraction of the cost (a radius search of PCL's k-d tree costs
// 3-6 us a point on the sensor's 3 mm voxels, and a whole frame has 20,000 skin
// points). PCL's implementation is this one's test oracle.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace handpose {

struct EuclideanClusterOptions {
  double tolerance_m = 0.009;  // points nearer than this are in one cluster
  int min_points = 1;          // smaller clusters are dropped
  int max_points = 1 << 30;    // and larger ones too (PCL's rule: not split)
};

// The clusters, largest first (equal sizes: the one holding the lower index
// first), each a list of point indices in increasing order: PCL's order, made
// deterministic on ties.
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const EuclideanClusterOptions& options);

}  // namespace handpose
