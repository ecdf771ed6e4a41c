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
option(QUADIFY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(QUADIFY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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
