add_executable(core_tests
  mesh_test.cpp
  validation_test.cpp
  geometry_test.cpp
  quality_test.cpp
  field_test.cpp
  harmonic_field_test.cpp
  surface_field_test.cpp
  attached_field_test.cpp
  numerical_test.cpp
  pairing_test.cpp
  planar_scoring_test.cpp
  surface_scoring_test.cpp
  pairing_strategy_test.cpp
  flip_test.cpp
  option_names_test.cpp
  repair_test.cpp
  matching_test.cpp
  split_test.cpp
  surface_projection_test.cpp
  smoothing_test.cpp
  metrics_test.cpp
  pipeline_test.cpp
  retriangulate_test.cpp
  spatial_order_test.cpp
  regression_test.cpp
  robustness_test.cpp
  surface_test.cpp
  cdt_test.cpp
  remesh_test.cpp
  remesh_outline_test.cpp
  planar_overlap_test.cpp
)
# cdt_test reads the core's internal headers (retriangulate/).
target_include_directories(core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(core_tests PRIVATE quadify_core quadify_test_fixtures GTest::gtest_main)
quadify_unity_build(core_tests)

# LEMON's unweighted maximum matching, the independent reference for repair's cardinality; C++17 for the reason
# core/CMakeLists.txt gives.
find_package(LEMON REQUIRED CONFIG NAMES lemon LEMON)
add_library(quadify_test_max_cardinality OBJECT max_cardinality.cpp)
target_include_directories(quadify_test_max_cardinality SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
set_target_properties(quadify_test_max_cardinality PROPERTIES CXX_STANDARD 17)
target_sources(core_tests PRIVATE $<TARGET_OBJECTS:quadify_test_max_cardinality>)
gtest_discover_tests(core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
