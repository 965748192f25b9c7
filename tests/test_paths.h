// Paths of the bundled models for tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace handpose::test {

inline std::string MeshPath() {
  return std::string(HANDPOSE_MODELS_DIR) + "/webxr-generic-hand/right.glb";
}
inline std::string RigPath() { return std::string(HANDPOSE_MODELS_DIR) + "/rigs/default.yaml"; }

// A scratch folder of this test process alone: ctest runs tests in parallel
// processes, and fixed file names in the shared temp folder would collide.
inline std::string TempPath(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/handpose-test-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

}  // namespace handpose::test
