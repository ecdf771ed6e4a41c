# quadify_server_lib: the MeshConverter service (status mapping, worker pool; the translation is quadify_wire's); quadify-server: flags.
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # checks the PEM files before gRPC sees them; hashes tokens

add_library(quadify_server_lib
  status_mapping.cpp
  worker_pool.cpp
  admission.cpp
  pem.cpp
  token_auth.cpp
  credentials.cpp
  service.cpp
  server.cpp
  warm_up.cpp
)
target_include_directories(quadify_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadify_server_lib
  PUBLIC quadify_core quadify_wire quadify_proto gRPC::grpc++ spdlog::spdlog Threads::Threads
  PRIVATE gRPC::grpc++_reflection OpenSSL::SSL OpenSSL::Crypto)

add_executable(quadify-server main.cpp)
target_link_libraries(quadify-server PRIVATE quadify_server_lib CLI11::CLI11 absl::synchronization)
