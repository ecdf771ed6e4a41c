# The Python client package (`import quadify`): the sources live in python/quadify; the build generates the
# protobuf messages and the gRPC stub beside them, into build/python/quadify/_proto (never committed). The package
# joins the two folders (quadify/__init__.py), so both go on PYTHONPATH: build/python and python.
#
# The .proto is copied to quadify/_proto/ first and compiled from there, so that the generated modules import each
# other as `quadify._proto.…` (compiled in place they would be a top-level `quadify.v1`, which this package shadows).
find_package(Protobuf REQUIRED)
find_program(QUADIFY_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(QUADIFY_PYTHON3 /usr/bin/python3 CACHE FILEPATH
    "Python with Debian's python3-grpcio, python3-protobuf and python3-numpy, for the Python client's tests")

set(python_out ${CMAKE_CURRENT_BINARY_DIR})
set(stub_dir ${python_out}/quadify/_proto)
set(stubs ${stub_dir}/__init__.py ${stub_dir}/quadify_pb2.py ${stub_dir}/quadify_pb2_grpc.py)
add_custom_command(
  OUTPUT ${stubs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stub_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/proto/quadify/v1/quadify.proto ${stub_dir}/quadify.proto
  COMMAND protobuf::protoc
    --proto_path=${python_out}
    --python_out=${python_out}
    --grpc_python_out=${python_out}
    --plugin=protoc-gen-grpc_python=${QUADIFY_GRPC_PYTHON_PLUGIN}
    ${stub_dir}/quadify.proto
  COMMAND ${CMAKE_COMMAND} -E touch ${stub_dir}/__init__.py
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/quadify/v1/quadify.proto protobuf::protoc
  COMMENT "protoc quadify.proto for Python"
  VERBATIM)
add_custom_target(quadify_python ALL DEPENDS ${stubs})

if(QUADIFY_BUILD_TESTS)
  # pytest against real quadify-server processes (started on port 0 by the fixtures) and the real CLI to compare
  # with; one ctest test per file, so that they run in parallel.
  set(python_tests wire convert errors fields cli_parity many meshio channel tls retriangulate)
  foreach(name ${python_tests})
    add_test(NAME python.${name}
      COMMAND ${QUADIFY_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py)
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${python_out}:${CMAKE_CURRENT_SOURCE_DIR};QUADIFY_SERVER_BIN=$<TARGET_FILE:quadify-server>;QUADIFY_CLI_BIN=$<TARGET_FILE:quadify>;QUADIFY_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;QUADIFY_REPO=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
