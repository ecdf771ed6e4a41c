# quadify_proto: the generated messages and gRPC stubs of quadify.v1 (and the grpc.health.v1 client stub), and
# packed.hpp, block copies between flat arrays and packed fields.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(QUADIFY_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/quadify/v1/quadify.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto
)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})

set(generated_sources)
foreach(proto ${QUADIFY_PROTOS})
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${relative})
  set(outputs
    ${generated_dir}/${stem}.pb.cc ${generated_dir}/${stem}.pb.h
    ${generated_dir}/${stem}.grpc.pb.cc ${generated_dir}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${generated_dir}
      --grpc_out=${generated_dir}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${proto}
    DEPENDS ${proto} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${relative}"
    VERBATIM)
  list(APPEND generated_sources ${generated_dir}/${stem}.pb.cc ${generated_dir}/${stem}.grpc.pb.cc)
endforeach()

add_library(quadify_proto ${generated_sources})
target_include_directories(quadify_proto SYSTEM PUBLIC ${generated_dir})
target_include_directories(quadify_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)  # packed.hpp
target_link_libraries(quadify_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to make warning-clean.
target_compile_options(quadify_proto PRIVATE -w)
set_target_properties(quadify_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# quadify_wire: the messages <-> core types, both ways, written once (include/quadify/wire): the server reads requests
# and writes responses with it, the client the other way round. No channel or server code.
add_library(quadify_wire wire/convert.cpp wire/faults.cpp)
target_link_libraries(quadify_wire PUBLIC quadify_core quadify_proto)
set_target_properties(quadify_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
