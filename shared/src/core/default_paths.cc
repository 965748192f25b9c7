#include "handpose/core/default_paths.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace handpose {
namespace {

// <prefix>/share/handpose/models when this library is in <prefix>/<libdir>
// (whatever program loaded it: a tool, python3) or this program is
// <prefix>/bin/<tool> (a static build).
std::string InstalledModelsDir() {
  std::vector<std::filesystem::path> candidates;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&InstalledModelsDir), &self) != 0 && self.dli_fname) {
    candidates.push_back(std::filesystem::path(self.dli_fname).parent_path() /
                         HANDPOSE_MODELS_FROM_LIBDIR);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / HANDPOSE_INSTALL_MODELS_DIR);
  for (const std::filesystem::path& dir : candidates) {
    if (std::filesystem::is_directory(dir / "webxr-generic-hand", ec)) {
      return dir.lexically_normal().string();
    }
  }
  return "";
}

}  // namespace

std::string ModelsDir() {
  if (const char* dir = std::getenv("HANDPOSE_MODELS"); dir != nullptr && *dir != '\0') return dir;
  static const std::string installed = InstalledModelsDir();
  return installed.empty() ? HANDPOSE_SOURCE_MODELS_DIR : installed;
}

std::string DefaultMeshPath() { return ModelsDir() + "/webxr-generic-hand/right.glb"; }
std::string DefaultRigPath() { return ModelsDir() + "/rigs/default.yaml"; }
std::string DefaultMappingPath() { return ModelsDir() + "/robots/bh8_fingertip.yaml"; }

}  // namespace handpose
