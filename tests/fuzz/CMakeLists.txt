# libFuzzer targets (QUADIFY_FUZZ, clang only; scripts/fuzz builds and runs them), one per parser or request path,
# and make_seeds, which writes their small generated seeds. Everything in this build has ASan and UBSan.
find_package(GTest REQUIRED)  # samples.hpp's helpers include gtest (header only here)
if(NOT TARGET quadify_test_fixtures)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/support)
endif()

set(fuzz_mesh_readers msh vtk obj off triangle)
foreach(name ${fuzz_mesh_readers} samples_csv field_spec convert_request)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE quadify_mesh_io)
endforeach()
target_link_libraries(fuzz_samples_csv PRIVATE quadify_client_lib)
target_link_libraries(fuzz_field_spec PRIVATE quadify_client_lib)
target_link_libraries(fuzz_convert_request PRIVATE quadify_server_lib quadify_client_lib)

add_executable(make_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/tests/mesh_io/samples.cpp)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/mesh_io)
target_link_libraries(make_seeds PRIVATE quadify_test_fixtures quadify_client_lib GTest::gtest)
