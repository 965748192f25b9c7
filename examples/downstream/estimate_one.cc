// Estimates the hand pose in one frame pair of a two-camera clip (handdb clip)
// with an installed handpose: open a database, take the background from the
// clip's first frames, estimate frame FRAME, print the angles.
//   estimate_one DB.h5 CLIP_DIR [FRAME]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "handpose/core/error.h"
#include "handpose/database/pose_database.h"
#include "handpose/matcher/pose_estimator.h"
#include "handpose/matcher/stereo_source.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: estimate_one DB.h5 CLIP_DIR [FRAME]\n");
    return 2;
  }
  const std::string clip = argv[2];
  const long long wanted = argc > 3 ? std::atoll(argv[3]) : 20;
  try {
    const handpose::PoseDatabase db = handpose::PoseDatabase::Open(argv[1]);
    handpose::CameraStereoSource source(clip + "/cam0.avi", clip + "/cam1.avi", {});
    handpose::PoseEstimator estimator(db, handpose::EstimatorOptions{});
    estimator.SetBackground(source.background());
    handpose::StereoFrame frame;
    while (source.Next(&frame) && frame.index < wanted) {
    }
    if (frame.index != wanted) {
      std::fprintf(stderr, "estimate_one: %s has no frame %lld\n", clip.c_str(), wanted);
      return 2;
    }
    const handpose::Estimate e = estimator.FromFrames(frame.images, frame.time_s);
    std::printf("frame %lld: hand %s, confidence %.3f\n", frame.index, e.hand ? "yes" : "no",
                e.confidence);
    if (!e.hand) return 1;
    for (int d = 0; d < handpose::kNumDofs; ++d) {
      std::printf("  %-20s %7.2f\n", handpose::DofTable()[d].name, e.pose.deg[d]);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "estimate_one: %s\n", e.what());
    return 2;
  }
}
