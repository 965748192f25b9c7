# A project of one's own that uses an installed handpose:
#   cmake -S examples/downstream -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example
#   build-example/estimate_one DB.h5 CLIP_DIR [FRAME]
cmake_minimum_required(VERSION 3.22)
project(handpose_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(handpose 0.2 REQUIRED)
add_executable(estimate_one estimate_one.cc)
target_link_libraries(estimate_one PRIVATE handpose::matcher)
