// Forearm inclination (paper section 3.2) and the wrist line that separates the
// hand from the forearm.
//
// The forearm enters the image across the border. S and E are the two contour
// points where the hand outline leaves the border. From each, the outline is
// followed into the image; every contour point gets a local slope (the direction
// of the chord between the points `slope_step` before and after it) and the
// standard deviation of those slopes over +/- `slope_window` points. The first
// point from S (and from E) where that deviation exceeds the threshold is S'
// (E'): there the straight forearm edge ends, at the wrist. We then refine: both
// sides are cut to the shorter, a least-squares line is fitted to each, and each
// side is followed on while it stays within 1.5 px of its line. The forearm
// direction is the mean of the two lines' directions (the paper's mean of L_S and
// L_E, with fitted lines instead of two-point lines), and the wrist is where the
// first of the two straight edges ends, measured along the forearm.
#pragma once

#include <opencv2/core.hpp>

#include "handpose/features/hand_region.h"

namespace handpose {

struct ForearmOptions {
  int slope_step = 5;                   // contour points either side for a local slope
  int slope_window = 6;                 // points either side for the slope deviation
  double slope_std_threshold_deg = 10;  // deviation that ends a straight forearm edge
  int min_edge_points = 8;              // fewer outline points a side: use the border normal
  void Check() const;                   // throws InputError
};

struct ForearmInclination {
  bool found = false;  // false: the region does not touch the image border
  // Image coordinates.
  cv::Point s, s_end, e, e_end;  // S, S', E, E'
  // Unit direction along the forearm, from the border into the image.
  cv::Point2d direction{0, -1};
  // Angle of `direction` from straight up, degrees, positive when the forearm
  // leans to the right (clockwise on screen). The correction rotates by -angle.
  double angle_deg = 0;
  // The wrist line: points p with (p - wrist_point) . direction < 0 are forearm.
  cv::Point2d wrist_point;
};

// `region` is one piece with its background border (LargestComponent's).
ForearmInclination EstimateForearmInclination(const HandRegion& region,
                                              const ForearmOptions& options);

// The hand side of the wrist line: `region` without the forearm side, cropped
// to what is left with a 1-pixel border of background (empty, area 0, when
// nothing is); `region` itself when no forearm was found. The wrist line is
// perpendicular to the forearm direction through whichever of S' and E' is
// nearer the border, so a late S' or E' (an outline that runs on straight into
// the hand) never cuts into the hand.
HandRegion CutAtWrist(const ForearmInclination& forearm, const HandRegion& region);

}  // namespace handpose
