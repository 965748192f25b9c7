# handpose_shared: the core both the builder and the matcher use — the hand model,
# the camera rig, the silhouette features, the pose database format and the
# Barrett hand's kinematics and serial protocol (the driver and the simulator agree
# through it).
add_library(handpose_shared
  src/core/checksum.cc
  src/core/default_paths.cc
  src/core/error.cc
  src/core/image_io.cc
  src/core/text_file.cc
  src/hand/hand_pose.cc
  src/hand/hand_model.cc
  src/rig/camera_rig.cc
  src/features/hand_region.cc
  src/features/forearm.cc
  src/features/reference_point.cc
  src/features/feature_extractor.cc
  src/database/database_format.cc
  src/database/hdf5_schema.cc
  src/database/mapped_file.cc
  src/database/pose_database.cc
  src/database/pose_database_writer.cc
  src/robot/barrett_hand.cc
  src/robot/barrett_protocol.cc
)
target_include_directories(handpose_shared PUBLIC include PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(handpose_shared
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} fmt::fmt
  PRIVATE assimp::assimp yaml-cpp nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES}
  PkgConfig::XXHASH)
target_compile_definitions(handpose_shared PUBLIC
  HANDPOSE_MODELS_DIR="${HANDPOSE_MODELS_DIR}"
  HANDPOSE_VERSION="${PROJECT_VERSION}")
