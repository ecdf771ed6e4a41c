# Unit tests of the client library: field SPECs, analytic grids, samples files, reports, SVG, the load generator
# against an in-process server (which is why the server library is linked). The translation's are in tests/wire.
add_executable(client_tests
  field_spec_test.cpp
  attached_source_test.cpp
  report_test.cpp
  svg_test.cpp
  bench_test.cpp
  channel_test.cpp
  batch_test.cpp
  conversion_test.cpp
)
target_link_libraries(client_tests PRIVATE quadify_client_lib quadify_server_lib quadify_test_fixtures GTest::gtest_main)
quadify_unity_build(client_tests)
target_compile_definitions(client_tests PRIVATE QUADIFY_TEST_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(client_tests TEST_PREFIX "client." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
