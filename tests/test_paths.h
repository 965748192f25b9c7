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
// Removed when the process ends, as every run of the suite would otherwise
// leave its databases and clips behind (gigabytes a run); a child forked by
// a test (a simulator, a server) leaves it to its parent.
class ScratchDir {
 public:
  ScratchDir()
      : owner_(getpid()),
        path_(::testing::TempDir() + "/handpose-test-" + std::to_string(owner_)) {}
  ~ScratchDir() {
    std::error_code ignored;  // a test's file still open elsewhere is no reason to fail
    if (getpid() == owner_) std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  pid_t owner_;
  std::string path_;
};

inline std::string TempPath(const std::string& name) {
  static const ScratchDir scratch;
  std::filesystem::create_directories(scratch.path());  // made here: a test may remove it
  return scratch.path() + "/" + name;
}

}  // namespace handpose::test
