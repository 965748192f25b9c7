# The core both the builder and the matcher use, a library per concern. It needs
# only its own dependencies (no OSMesa, MuJoCo, TBB or CLI11).
set(inc ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Errors and exit codes, the log, paths of the bundled models, image and text files, checksums.
handpose_library(NAME core INCLUDE ${inc}
  SOURCES src/core/checksum.cc src/core/default_paths.cc src/core/error.cc src/core/image_io.cc
          src/core/log.cc src/core/text_file.cc
  # fmt: log.h formats its messages in the caller.
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt
  PRIVATE PkgConfig::XXHASH ${CMAKE_DL_LIBS})
target_include_directories(handpose_core PUBLIC $<BUILD_INTERFACE:${HANDPOSE_GENERATED_DIR}>)
add_dependencies(handpose_core handpose_version_header)
# Installed, the models are found relative to this library (whatever loaded
# it: a tool, Python) or to the program.
file(RELATIVE_PATH models_from_libdir /${CMAKE_INSTALL_LIBDIR} /${HANDPOSE_INSTALL_MODELS_DIR})
target_compile_definitions(handpose_core PRIVATE
  HANDPOSE_SOURCE_MODELS_DIR="${HANDPOSE_MODELS_DIR}"
  HANDPOSE_INSTALL_MODELS_DIR="${HANDPOSE_INSTALL_MODELS_DIR}"
  HANDPOSE_MODELS_FROM_LIBDIR="${models_from_libdir}")

# The hand: the 21-DOF pose, the rigged mesh (glTF through assimp), forward kinematics.
handpose_library(NAME hand INCLUDE ${inc}
  SOURCES src/hand/hand_pose.cc src/hand/hand_model.cc src/hand/fingers.cc src/hand/arm.cc
  PUBLIC handpose_core Eigen3::Eigen
  PRIVATE fmt::fmt assimp::assimp nlohmann_json::nlohmann_json)

# The two-camera rig, as data.
handpose_library(NAME rig INCLUDE ${inc}
  SOURCES src/rig/camera_rig.cc src/rig/calibration_board.cc
  PUBLIC handpose_core Eigen3::Eigen
  PRIVATE fmt::fmt yaml-cpp)

# Silhouettes of the posed mesh on the CPU (what a fit renders), agreeing with OSMesa's.
handpose_library(NAME render INCLUDE ${inc}
  SOURCES src/render/silhouette_rasterizer.cc
  PUBLIC handpose_hand handpose_rig opencv_core)
# Its span loop vectorises its selects only when GCC may assume that float
# operations do not trap (no exceptions are enabled); the same bits either way.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/render/silhouette_rasterizer.cc PROPERTIES COMPILE_OPTIONS
                              -fno-trapping-math)
endif()

# The silhouette features: one code path for renders and camera frames.
handpose_library(NAME features INCLUDE ${inc}
  SOURCES src/features/hand_region.cc src/features/run_pieces.cc src/features/forearm.cc src/features/reference_point.cc
          src/features/outer_border.cc
          src/features/chamfer_distance.cc
          src/features/feature_extractor.cc src/features/fine_cells.cc src/features/mask_warp.cc
  PUBLIC handpose_core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The pose database file format: the writer, the checked memory-mapped reader.
handpose_library(NAME database INCLUDE ${inc}
  SOURCES src/database/database_format.cc src/database/hdf5_schema.cc src/database/mapped_file.cc
          src/database/pose_database.cc src/database/pose_database_writer.cc
          src/database/cell_index.cc
  PUBLIC handpose_features handpose_hand handpose_rig
  PRIVATE fmt::fmt PkgConfig::XXHASH hdf5::hdf5)

# RGB-D frames on disk (colour and 16-bit depth PNGs, the TUM association list).
handpose_library(NAME rgbd_io INCLUDE ${inc}
  SOURCES src/rgbd/rgbd_sequence.cc
  PUBLIC handpose_core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The Barrett BH8: kinematics (paper 2, eq. 16-19) and the serial protocol, which
# the driver and the simulator share.
handpose_library(NAME barrett INCLUDE ${inc}
  SOURCES src/barrett/barrett_hand.cc src/barrett/barrett_protocol.cc
  PUBLIC handpose_core Eigen3::Eigen
  PRIVATE fmt::fmt)
