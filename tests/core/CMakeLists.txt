add_executable(core_tests
  mesh_test.cpp
  validation_test.cpp
  quality_test.cpp
  field_test.cpp
  cross_field_test.cpp
  pairing_test.cpp
  repair_test.cpp
  matching_test.cpp
  split_test.cpp
  smoothing_test.cpp
  metrics_test.cpp
  pipeline_test.cpp
  robustness_test.cpp
)
target_link_libraries(core_tests PRIVATE quadify_core quadify_test_fixtures GTest::gtest_main)
gtest_discover_tests(core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
