// handdb render --pose "name=deg,..." --camera 0|1 [--shaded] [--hand left|right] --out P.png
#include <opencv2/imgcodecs.hpp>

#include <cstdio>

#include "commands.h"
#include "handpose/builder/lens_renderer.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/image_io.h"

namespace handpose::cli {
namespace {

struct RenderArgs {
  std::string pose;
  int camera = 0;
  bool shaded = false;
  std::string hand = "right";
  std::string mesh = DefaultMeshPath();
  std::string rig = DefaultRigPath();
  std::string out;
};

}  // namespace

Action AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render one pose as a camera of the rig sees it");
  cmd->add_option("--pose", args->pose, "angles as name=degrees,... (others 0)");
  cmd->add_option("--camera", args->camera, "camera of the rig")->check(CLI::Range(0, 1));
  cmd->add_flag("--shaded", args->shaded, "skin colour and lighting instead of the silhouette");
  cmd->add_option("--hand", args->hand, "right or left")->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--mesh", args->mesh, "rigged hand mesh (glTF/GLB)")->capture_default_str();
  cmd->add_option("--rig", args->rig, "camera rig (YAML)")->capture_default_str();
  cmd->add_option("--out", args->out, "output PNG")->required();
  return [args]() {
    const HandPose pose = HandPose::Parse(args->pose, "--pose");
    const HandModel model = HandModel::Load(args->mesh);
    const CameraRig rig = CameraRig::Load(args->rig);
    const PinholeCamera& camera = rig.cameras[args->camera];
    PosedMesh mesh;
    model.Pose(pose, args->hand == "left" ? Handedness::kLeft : Handedness::kRight, &mesh);
    LensRenderer renderer(camera);  // through the camera's lens, as the database sees it
    cv::Mat image;
    if (args->shaded) {
      renderer.RenderShaded(mesh, ShadingOptions{}, &image);
    } else {
      renderer.RenderMask(mesh, &image);
    }
    WriteImage(args->out, image);
    return 0;
  };
}

}  // namespace handpose::cli
