#include "handpose/core/default_paths.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace handpose {
namespace {

// <prefix>/share/handpose/models when this program is <prefix>/bin/<tool>.
std::string InstalledModelsDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const std::filesystem::path dir = exe.parent_path().parent_path() / HANDPOSE_INSTALL_MODELS_DIR;
  return std::filesystem::is_directory(dir / "webxr-generic-hand", ec) ? dir.string() : "";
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
