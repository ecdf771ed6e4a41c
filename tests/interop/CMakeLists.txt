# Interoperability with independent peers (gmsh and meshio through /usr/bin/python3): files we write are read
# by them, files they write are read by us. The scripts exit 77 (skipped) only when a peer module is missing.
add_executable(interop_write_sample write_sample.cpp)
target_link_libraries(interop_write_sample PRIVATE quadify_mesh_io)
add_executable(interop_mesh_dump mesh_dump.cpp)
target_link_libraries(interop_mesh_dump PRIVATE quadify_mesh_io)

set(QUADIFY_PEER_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with the gmsh and meshio modules (Debian's)")
foreach(direction write read)
  add_test(NAME interop_${direction}
           COMMAND ${QUADIFY_PEER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interop_${direction}.py
                   $<TARGET_FILE:interop_write_sample> $<TARGET_FILE:interop_mesh_dump>
                   ${CMAKE_CURRENT_BINARY_DIR}/${direction}_files)
  set_tests_properties(interop_${direction} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
