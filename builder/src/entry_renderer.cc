#include "handpose/builder/entry_renderer.h"

#include <fmt/format.h>

#include "handpose/core/error.h"

namespace handpose {

EntryRenderer::EntryRenderer(const HandModel& model, const CameraRig& rig,
                             const FeatureExtractor& extractor, Handedness hand)
    : model_(model), rig_(rig), extractor_(extractor), hand_(hand) {
  for (int cam = 0; cam < CameraRig::kNumCameras; ++cam)
    cameras_[cam] = std::make_unique<LensRenderer>(rig.cameras[cam]);
}

DatabaseEntry EntryRenderer::Render(const HandPose& pose,
                                    std::array<cv::Mat, CameraRig::kNumCameras>* masks) {
  DatabaseEntry e;
  // Render the pose as stored (float), so that re-rendering a stored entry
  // (handdb verify) gives the same silhouettes to the pixel.
  HandPose stored;
  for (int d = 0; d < kNumDofs; ++d) {
    e.angles[d] = static_cast<float>(pose.deg[d]);
    stored.deg[d] = e.angles[d];
  }
  model_.Pose(stored, hand_, &mesh_);
  for (int cam = 0; cam < CameraRig::kNumCameras; ++cam) {
    cameras_[cam]->RenderMask(mesh_, &mask_);
    e.views[cam] = StoredView::From(extractor_.Extract(mask_));
    if (masks != nullptr) (*masks)[cam] = mask_.clone();
  }
  return e;
}

BuildContext ContextFromHeader(const DatabaseHeader& header, const std::string& mesh_path,
                               const std::string& db_path) {
  BuildContext c;
  c.model = std::make_unique<HandModel>(LoadDatabaseHand(header, mesh_path, db_path));
  c.rig = CameraRig::Parse(header.rig, db_path + " (rig attribute)");
  c.hand = DatabaseHandedness(header);
  if (c.extractor.options().ToJson() != header.feature_params) {
    throw InputError(db_path, "built with other feature parameters than this program's");
  }
  return c;
}

}  // namespace handpose
