// Paths of the bundled models for tests.
#pragma once

#include <string>

namespace handpose::test {

inline std::string MeshPath() {
  return std::string(HANDPOSE_MODELS_DIR) + "/webxr-generic-hand/right.glb";
}
inline std::string RigPath() { return std::string(HANDPOSE_MODELS_DIR) + "/rigs/default.yaml"; }

}  // namespace handpose::test
