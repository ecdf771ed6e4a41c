# quadify_mesh_io: readers, writers and their error reports; the gmsh-made fixtures in tests/data.
add_executable(quadify_mesh_io_tests
  mesh_io_test.cpp
  read_msh_test.cpp
  read_vtk_test.cpp
  read_obj_off_test.cpp
  read_triangle_test.cpp
  read_stl_test.cpp
  data_arrays_test.cpp
  surfaces_test.cpp
  samples.cpp
  malformed_test.cpp
  write_test.cpp
  fixtures_test.cpp
)
target_link_libraries(quadify_mesh_io_tests PRIVATE quadify_mesh_io GTest::gtest_main)
target_compile_definitions(quadify_mesh_io_tests PRIVATE
  QUADIFY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
gtest_discover_tests(quadify_mesh_io_tests TEST_PREFIX "mesh_io." DISCOVERY_TIMEOUT 60)
