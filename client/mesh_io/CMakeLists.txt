# quadify_mesh_io: mesh files in and out (.msh, .vtk, .obj, .off, .stl, Triangle .node/.ele). Used by the client only.
add_library(quadify_mesh_io STATIC
  src/mesh_io.cpp
  src/reader_support.cpp
  src/read_msh.cpp
  src/read_vtk.cpp
  src/read_obj_off.cpp
  src/read_triangle.cpp
  src/read_stl.cpp
  src/output.cpp
  src/write_mesh.cpp
)
target_include_directories(quadify_mesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadify_mesh_io PUBLIC quadify_core)
quadify_precompile_core_headers(quadify_mesh_io)
