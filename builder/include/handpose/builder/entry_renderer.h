// One database entry from one pose: pose the hand, render both cameras' silhouettes,
// extract the features. The builder runs one per worker thread; verify and inspect
// use it to redo an entry.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "handpose/builder/lens_renderer.h"
#include "handpose/database/database_format.h"
#include "handpose/features/feature_extractor.h"
#include "handpose/hand/hand_model.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

class EntryRenderer {
 public:
  // The model, rig and extractor must outlive the renderer.
  EntryRenderer(const HandModel& model, const CameraRig& rig, const FeatureExtractor& extractor,
                Handedness hand);
  // The entry of `pose` (rendered at its angles rounded to float, as stored);
  // `masks`, when given, receives the two silhouettes.
  DatabaseEntry Render(const HandPose& pose,
                       std::array<cv::Mat, CameraRig::kNumCameras>* masks = nullptr);

 private:
  const HandModel& model_;
  const CameraRig& rig_;
  const FeatureExtractor& extractor_;
  Handedness hand_;
  std::array<std::unique_ptr<LensRenderer>, CameraRig::kNumCameras> cameras_;
  PosedMesh mesh_;
  cv::Mat mask_;
};

// What a database was built from, rebuilt from its header: the mesh (which must
// be the one whose digest the header names), the hand shape, handedness and rig.
struct BuildContext {
  std::unique_ptr<HandModel> model;
  CameraRig rig;
  Handedness hand = Handedness::kRight;
  FeatureExtractor extractor;
};
// Throws InputError when the mesh is not the database's or the header is unreadable.
BuildContext ContextFromHeader(const DatabaseHeader& header, const std::string& mesh_path,
                               const std::string& db_path);

}  // namespace handpose
