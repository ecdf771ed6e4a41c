add_subdirectory(mesh_io)
# filled in by the module's own work
