add_subdirectory(mesh_io)

# quadify_client_lib: field SPECs, the RPC's client side, metrics reports, SVG pictures, the subcommands (bench: the
# load generator).
# quadify: the command line.
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(quadify_client_lib
  field_spec.cpp
  attached_source.cpp
  report.cpp
  svg.cpp
  channel.cpp
  rpc.cpp
  target.cpp
  conversion.cpp
  commands.cpp
  batch.cpp
  bench.cpp
)
target_include_directories(quadify_client_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadify_client_lib
  PUBLIC quadify_core quadify_mesh_io quadify_wire quadify_proto gRPC::grpc++ nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11)
quadify_unity_build(quadify_client_lib)

add_executable(quadify main.cpp)
target_link_libraries(quadify PRIVATE quadify_client_lib CLI11::CLI11)
