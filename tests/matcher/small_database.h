// The bundled small grid (models/grids/small.yaml) built into a temporary
// database, for the matcher tests that need a real one.
#pragma once

#include <filesystem>
#include <string>

#include "handpose/builder/database_builder.h"
#include "handpose/database/pose_database.h"
#include "test_paths.h"

namespace handpose::test {

// Builds it under TempPath(file_name) and opens it.
inline PoseDatabase* NewSmallDatabase(const std::string& file_name) {
  BuildOptions o;
  o.grid_path = std::string(HANDPOSE_MODELS_DIR) + "/grids/small.yaml";
  o.out_path = TempPath(file_name);
  o.mesh_path = MeshPath();
  o.rig_path = RigPath();
  o.progress = false;
  std::filesystem::remove(o.out_path + ".journal");
  BuildDatabase(o);
  return new PoseDatabase(PoseDatabase::Open(o.out_path));
}

}  // namespace handpose::test
