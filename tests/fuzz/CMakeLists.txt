# One fuzz target per parser or request path. With QUADIFY_FUZZ (clang only; scripts/fuzz builds and runs them)
# they are libFuzzer programs, beside make_seeds, which writes their small generated seeds. Otherwise (the normal
# suite) each is linked with replay_main.cpp, and a test replays its inputs in tests/data/fuzz-regressions.
set(fuzz_targets msh vtk obj off triangle stl samples_csv field_spec convert_request)

foreach(name ${fuzz_targets})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE quadify_mesh_io)
  if(QUADIFY_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    set(inputs ${PROJECT_SOURCE_DIR}/tests/data/fuzz-regressions/fuzz_${name})
    if(EXISTS ${inputs})
      add_test(NAME fuzz_regressions.${name} COMMAND fuzz_${name} ${inputs})
    endif()
  endif()
endforeach()
target_link_libraries(fuzz_samples_csv PRIVATE quadify_client_lib)
target_link_libraries(fuzz_field_spec PRIVATE quadify_client_lib)
target_link_libraries(fuzz_convert_request PRIVATE quadify_server_lib quadify_client_lib)

# make_seeds in both builds: the normal one uses it to check that the seeds read the same before and after a
# reader changes (tests/interop/mesh_dump prints what was read).
find_package(GTest REQUIRED)  # samples.hpp's helpers include gtest (header only here)
if(NOT TARGET quadify_test_fixtures)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/support)
endif()
add_executable(make_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/tests/mesh_io/samples.cpp)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/mesh_io)
target_link_libraries(make_seeds PRIVATE quadify_test_fixtures quadify_client_lib GTest::gtest)
