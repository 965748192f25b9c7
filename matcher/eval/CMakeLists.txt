# handpose_eval: the pipeline against ground truth — errors per DOF, the
# baselines, the report and its plots, and the simulated hand's report.
handpose_library(NAME eval INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/error_report.cc src/arm_report.cc src/evaluation.cc src/plots.cc src/sim_report.cc
    src/test_set_index.cc
  PUBLIC handpose_matcher
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json handpose_barrett opencv_videoio)
