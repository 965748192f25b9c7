cmake_minimum_required(VERSION 3.22)
project(handpose VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Two-camera hand pose estimation that drives a robot hand")

# Release by default: the builder renders ~770k poses and the matcher runs at
# hundreds of frame pairs per second; a Debug default would mislead every figure.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Shared libraries, so that an installed package's users link only what its
# public headers need; calls within a library still inline
# (-fno-semantic-interposition), and the tools find their libraries relative to
# themselves once installed.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
# No multiply-add fused where the target has FMA (the AVX-512 clones of
# handpose/core/vector_clones.h): one rounding or two would make a database
# depend on the machine that built it.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition> -ffp-contract=off)
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# What to build. The core (shared/) needs only its own dependencies; the rest
# is optional, each part with the packages it needs.
option(HANDPOSE_BUILD_BUILDER "The builder and handdb (OSMesa, TBB)" ON)
option(HANDPOSE_BUILD_MATCHER "The matcher, robot drive, evaluation and handmatch" ON)
option(HANDPOSE_BUILD_SIMULATOR "handrobot-sim, the MuJoCo Barrett hand" ON)
option(HANDPOSE_BUILD_PYTHON "The Python module (pybind11), when pybind11 and python3-dev are found" ON)
option(HANDPOSE_BUILD_ROS "The ROS 1 nodes, when Debian's roscpp and messages are found" ON)
option(HANDPOSE_BUILD_RGBD "The RGB-D front end (PCL; libfreenect for a live Kinect), when PCL is found" ON)
option(HANDPOSE_BUILD_TESTS "The tests (GoogleTest)" ON)
option(HANDPOSE_BUILD_BENCHMARKS "The benchmarks (Google Benchmark)" OFF)
option(HANDPOSE_WITH_FAISS "FAISS and hnswlib as peers in bench_search" OFF)
option(HANDPOSE_WERROR "Treat warnings as errors (CI)" OFF)

set(HANDPOSE_INSTALL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/handpose/models)
set(HANDPOSE_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/handpose)

# Warnings for our own code, one place (linked PRIVATE by every target).
add_library(handpose_warnings INTERFACE)
target_compile_options(handpose_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor
                       -Wcast-align -Wunused -Woverloaded-virtual -Wimplicit-fallthrough
                       $<$<BOOL:${HANDPOSE_WERROR}>:-Werror>)
install(TARGETS handpose_warnings EXPORT handposeTargets)

# The version and commit every tool prints (--version), rewritten when they change.
set(HANDPOSE_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(handpose_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${HANDPOSE_GENERATED_DIR}/handpose/version.h -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${HANDPOSE_GENERATED_DIR}/handpose/version.h
  COMMENT "handpose/version.h")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(HandposeTargets)

# The core's own dependencies.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# The tools' and the optional parts'.
if(HANDPOSE_BUILD_BUILDER OR HANDPOSE_BUILD_MATCHER OR HANDPOSE_BUILD_SIMULATOR)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui calib3d)
  find_package(CLI11 REQUIRED)
endif()
if(HANDPOSE_BUILD_BUILDER OR HANDPOSE_BUILD_MATCHER)
  find_package(TBB REQUIRED)
endif()
if(HANDPOSE_BUILD_BUILDER OR HANDPOSE_BUILD_SIMULATOR)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()
if(HANDPOSE_BUILD_SIMULATOR)
  # MuJoCo by hand: Debian's mujocoConfig.cmake (2.2.2-3) names an include folder,
  # /usr/include/libqhull_r/, that no package installs, so its imported target fails.
  find_library(MUJOCO_LIBRARY mujoco)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  if(NOT MUJOCO_LIBRARY OR NOT MUJOCO_INCLUDE_DIR)
    message(WARNING "MuJoCo not found: handrobot-sim is not built (install libmujoco-dev)")
    set(HANDPOSE_BUILD_SIMULATOR OFF)
  else()
    add_library(handpose_mujoco INTERFACE)
    target_link_libraries(handpose_mujoco INTERFACE ${MUJOCO_LIBRARY})
    target_include_directories(handpose_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  endif()
endif()
if(HANDPOSE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(HANDPOSE_BUILD_PYTHON AND HANDPOSE_BUILD_MATCHER)
  # Debian's python3 (with python3-numpy), not another one first on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(WARNING "pybind11 or python3-dev not found: the Python module is not built")
    set(HANDPOSE_BUILD_PYTHON OFF)
  endif()
else()
  set(HANDPOSE_BUILD_PYTHON OFF)
endif()
if(HANDPOSE_BUILD_ROS AND HANDPOSE_BUILD_MATCHER)
  pkg_check_modules(ROSCPP IMPORTED_TARGET roscpp)
  if(NOT ROSCPP_FOUND OR NOT EXISTS /usr/include/sensor_msgs/JointState.h
     OR NOT EXISTS /usr/include/tf2_msgs/TFMessage.h OR NOT EXISTS /usr/lib/gencpp/gen_cpp.py
     OR NOT EXISTS /usr/lib/genpy/gensrv_py.py)
    message(WARNING "ROS (libroscpp-dev, libsensor-msgs-dev, libtf2-msgs-dev) not found: the ROS nodes are not built")
    set(HANDPOSE_BUILD_ROS OFF)
  endif()
else()
  set(HANDPOSE_BUILD_ROS OFF)
endif()

if(HANDPOSE_BUILD_RGBD AND HANDPOSE_BUILD_MATCHER)
  # PCL by hand: Debian's PCLConfig.cmake pulls in VTK, whose config (9.1) asks
  # for MPI targets nobody defined; the libraries we use need none of that.
  find_path(PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.14 pcl-1.12)
  set(pcl_libraries)
  foreach(component common filters kdtree search segmentation surface)
    find_library(PCL_${component}_LIBRARY pcl_${component})
    if(PCL_${component}_LIBRARY)
      list(APPEND pcl_libraries ${PCL_${component}_LIBRARY})
    else()
      set(PCL_INCLUDE_DIR PCL_INCLUDE_DIR-NOTFOUND)
    endif()
  endforeach()
  if(NOT PCL_INCLUDE_DIR)
    message(WARNING "PCL (libpcl-dev) not found: the RGB-D front end is not built")
    set(HANDPOSE_BUILD_RGBD OFF)
  else()
    add_library(handpose_pcl INTERFACE)
    target_include_directories(handpose_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIR})
    target_link_libraries(handpose_pcl INTERFACE ${pcl_libraries})
    pkg_check_modules(FREENECT IMPORTED_TARGET libfreenect)
    find_library(FREENECT_SYNC_LIBRARY freenect_sync)
  endif()
else()
  set(HANDPOSE_BUILD_RGBD OFF)
endif()

# The source tree's models/ folder, for binaries run from the build tree;
# installed binaries find theirs under the prefix (shared/src/core/default_paths.cc).
set(HANDPOSE_MODELS_DIR "${CMAKE_SOURCE_DIR}/models")

add_subdirectory(shared)
if(HANDPOSE_BUILD_BUILDER)
  add_subdirectory(builder)
endif()
if(HANDPOSE_BUILD_MATCHER OR HANDPOSE_BUILD_SIMULATOR)
  add_subdirectory(matcher)
endif()
if(HANDPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation: tools, libraries, headers, the CMake package and the models.
install(DIRECTORY shared/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${HANDPOSE_GENERATED_DIR}/handpose DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${HANDPOSE_INSTALL_MODELS_DIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT handposeTargets NAMESPACE handpose:: DESTINATION ${HANDPOSE_INSTALL_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/handposeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/handposeConfig.cmake
  INSTALL_DESTINATION ${HANDPOSE_INSTALL_CMAKE_DIR}
  PATH_VARS HANDPOSE_INSTALL_MODELS_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/handposeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/handposeConfig.cmake ${CMAKE_BINARY_DIR}/handposeConfigVersion.cmake
  DESTINATION ${HANDPOSE_INSTALL_CMAKE_DIR})

# A Debian package of the installed tree: cpack -G DEB in the build folder.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME handpose)
set(CPACK_PACKAGE_CONTACT "handpose developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
include(CPack)
