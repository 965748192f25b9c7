#include "handpose/core/default_paths.h"

#include <cstdlib>

namespace handpose {

std::string ModelsDir() {
  if (const char* dir = std::getenv("HANDPOSE_MODELS"); dir != nullptr && *dir != '\0') return dir;
  return HANDPOSE_MODELS_DIR;
}

std::string DefaultMeshPath() { return ModelsDir() + "/webxr-generic-hand/right.glb"; }
std::string DefaultRigPath() { return ModelsDir() + "/rigs/default.yaml"; }

}  // namespace handpose
