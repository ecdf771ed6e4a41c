cmake_minimum_required(VERSION 3.25)
project(quadify VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUADIFY_BUILD_TESTS "Build the GoogleTest suites" ON)
option(QUADIFY_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Sanitizers (scripts/test --sanitize): ON or address = AddressSanitizer and UndefinedBehaviorSanitizer, thread =
# ThreadSanitizer. Every report stops the program, so a test that triggers one fails.
set(QUADIFY_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON or address (ASan + UBSan), thread (TSan)")
set_property(CACHE QUADIFY_SANITIZE PROPERTY STRINGS OFF ON address thread)
# libFuzzer targets of tests/fuzz (scripts/fuzz), clang only; the whole build gets ASan + UBSan and coverage.
option(QUADIFY_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(QUADIFY_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(QUADIFY_SANITIZE OR QUADIFY_FUZZ)
  # float-cast-overflow is not part of GCC's "undefined" (clang's fuzz build found one such cast in spatial_order)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
endif()
if(QUADIFY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "QUADIFY_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)

if(QUADIFY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QUADIFY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(python)  # the Python client package: generated stubs, and its pytest suite
if(QUADIFY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
