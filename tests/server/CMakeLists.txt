# Unit tests of the server library: status mapping, and the service on an in-process server (port 0).
add_executable(server_tests
  status_mapping_test.cpp
  service_test.cpp
  admission_test.cpp
  worker_pool_test.cpp
  queue_test.cpp
  security_test.cpp
  warm_up_test.cpp
)
target_link_libraries(server_tests PRIVATE quadify_server_lib quadify_test_fixtures GTest::gtest_main)
quadify_unity_build(server_tests)
gtest_discover_tests(server_tests TEST_PREFIX "server." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# The wire library's tests (both sides' translation) go with the server's suite.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../wire ${CMAKE_CURRENT_BINARY_DIR}/../wire)
# The TLS tests make throwaway certificates at run time with this script (openssl).
target_compile_definitions(server_tests PRIVATE
  QUADIFY_MAKE_TEST_CERTS="${PROJECT_SOURCE_DIR}/tests/support/make_test_certs.sh")
