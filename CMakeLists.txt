cmake_minimum_required(VERSION 3.22)
project(handpose VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the builder renders ~770k poses and the matcher runs at
# hundreds of frames per second; a Debug default would mislead every figure.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
# MuJoCo by hand: Debian's mujocoConfig.cmake (2.2.2-3) names an include folder,
# /usr/include/libqhull_r/, that no package installs, so its imported target fails.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(handpose_mujoco INTERFACE)
target_link_libraries(handpose_mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(handpose_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# The source tree's models/ folder is the default place for the mesh, rigs and
# grids; installed or relocated binaries take --mesh/--rig/--grid instead.
set(HANDPOSE_MODELS_DIR "${CMAKE_SOURCE_DIR}/models")

add_subdirectory(shared)
add_subdirectory(builder)
add_subdirectory(matcher)

option(HANDPOSE_BUILD_BENCHMARKS "Build the benchmarks" ON)
if(HANDPOSE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # Benchmarks live beside the code they measure (shared/bench, ...).
  add_executable(bench_features shared/bench/features_bench.cc)
  # The masks it measures on are rendered with the builder (an executable may use both).
  target_link_libraries(bench_features PRIVATE handpose_builder benchmark::benchmark)
  # The search against FAISS and hnswlib; the pipeline end to end. They render their
  # queries and frames with the builder.
  find_package(faiss REQUIRED)
  find_package(OpenMP REQUIRED)
  add_executable(bench_search matcher/bench/search_bench.cc)
  target_link_libraries(bench_search PRIVATE handpose_matcher handpose_builder faiss OpenMP::OpenMP_CXX
    CLI11::CLI11)
  add_executable(bench_pipeline matcher/bench/pipeline_bench.cc)
  target_link_libraries(bench_pipeline PRIVATE handpose_matcher handpose_builder CLI11::CLI11)
  # Good frames against garbage: where the minimum confidence and the gates sit.
  add_executable(bench_confidence matcher/bench/confidence_bench.cc)
  target_link_libraries(bench_confidence PRIVATE handpose_matcher CLI11::CLI11 nlohmann_json::nlohmann_json)
  # The robot side: mappings, safety guard, and the serial line to the simulator.
  add_executable(bench_robot matcher/bench/robot_bench.cc)
  target_link_libraries(bench_robot PRIVATE handpose_matcher handpose_robot_sim benchmark::benchmark)
endif()

option(HANDPOSE_BUILD_TESTS "Build the tests" ON)
if(HANDPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
