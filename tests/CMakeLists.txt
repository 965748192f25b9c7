find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the source layout: tests/shared for the core, tests/builder for the builder.
add_executable(shared_tests
  shared/hand/hand_pose_test.cc
  shared/hand/hand_model_test.cc
  shared/features/feature_extractor_test.cc
  shared/database/pose_database_test.cc
)
target_include_directories(shared_tests PRIVATE . shared/features)
target_include_directories(shared_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(shared_tests PRIVATE handpose_shared ${HDF5_C_LIBRARIES} GTest::gtest_main)
gtest_discover_tests(shared_tests DISCOVERY_TIMEOUT 60)

add_executable(builder_tests
  builder/offscreen_renderer_test.cc
)
target_include_directories(builder_tests PRIVATE .)
target_link_libraries(builder_tests PRIVATE handpose_builder GTest::gtest_main)
gtest_discover_tests(builder_tests DISCOVERY_TIMEOUT 60)
