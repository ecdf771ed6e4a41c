find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(support)

# Each suite mirrors a source module; a module's suite is added once its folder has a CMakeLists.txt.
foreach(suite core mesh_io server e2e interop)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
