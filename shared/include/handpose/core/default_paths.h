// Where the bundled mesh and rig are. The source tree's models/ folder, or the
// folder named by HANDPOSE_MODELS when that is set (for relocated binaries).
#pragma once

#include <string>

namespace handpose {

std::string ModelsDir();
std::string DefaultMeshPath();  // <models>/webxr-generic-hand/right.glb
std::string DefaultRigPath();   // <models>/rigs/default.yaml

}  // namespace handpose
