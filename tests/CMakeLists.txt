find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(support)

# Each suite mirrors a source module; a module's suite is added once its folder has a CMakeLists.txt.
set(QUADIFY_TEST_SUITES "core;mesh_io;server;e2e;interop" CACHE STRING "Test suites to build")
foreach(suite ${QUADIFY_TEST_SUITES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()

# The fuzz targets' regression inputs, replayed without libFuzzer (scripts/fuzz runs the real fuzzing), with the
# full suite only.
if("mesh_io" IN_LIST QUADIFY_TEST_SUITES AND NOT QUADIFY_FUZZ)
  add_subdirectory(fuzz)
endif()
