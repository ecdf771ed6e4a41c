# Unit tests of quadify_wire: core -> proto -> core both ways (requests, responses, faults), and the enum tables.
add_executable(wire_tests
  enums_test.cpp
  request_test.cpp
  round_trip_test.cpp
)
target_include_directories(wire_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)  # requests.hpp
target_link_libraries(wire_tests PRIVATE quadify_wire quadify_mesh_io quadify_test_fixtures GTest::gtest_main)
quadify_unity_build(wire_tests)
gtest_discover_tests(wire_tests TEST_PREFIX "wire." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
