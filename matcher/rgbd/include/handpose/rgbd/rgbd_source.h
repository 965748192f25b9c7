// Where RGB-D frames come from: a recorded folder (rgbd_sequence.h) or a live
// Kinect v1 through libfreenect (colour and depth registered to it, in mm).
#pragma once

#include <memory>
#include <string>

#include "handpose/rgbd/rgbd_sequence.h"

namespace handpose {

class RgbdSource {
 public:
  virtual ~RgbdSource() = default;
  // The next frame; false at the end of a recording. A frame that cannot be
  // read comes with its `error` set and no images.
  virtual bool Next(RgbdFrame* frame) = 0;
  virtual const RgbdIntrinsics& intrinsics() const = 0;
};

// "kinect" or "kinect:N" (the N-th device): EnvironmentError when there is no
// such device or this build has no libfreenect. Anything else is a folder:
// InputError when it is not a readable sequence.
std::unique_ptr<RgbdSource> OpenRgbdSource(const std::string& spec);

}  // namespace handpose
