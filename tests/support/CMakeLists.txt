# Fixtures shared by every suite.
add_library(quadify_test_fixtures STATIC fixtures.cpp point_sets.cpp)
target_include_directories(quadify_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadify_test_fixtures PUBLIC quadify_core)
target_compile_definitions(quadify_test_fixtures PRIVATE QUADIFY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
if(TARGET quadify_mesh_io)
  target_link_libraries(quadify_test_fixtures PUBLIC quadify_mesh_io)
  target_compile_definitions(quadify_test_fixtures PRIVATE QUADIFY_TEST_HAVE_MESH_IO)
endif()
