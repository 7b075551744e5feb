# Generated code for the API, one library linked where needed (server, client, tests), plus the
# Python stubs the foreign-client test uses (tests/server/python_client_test.py).
set(SP_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/setupplanner/v1/setup_planner.proto
  # The standard health protocol: Debian ships no stubs for it (docs/DEPLOY.md).
  ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto)

add_library(sp_proto STATIC ${SP_PROTO_FILES})
target_link_libraries(sp_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(sp_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET sp_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET sp_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

# Python stubs (protoc + grpc_python_plugin from protobuf-compiler-grpc) into <build>/proto/python.
find_program(SP_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(SP_PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/python)
set(SP_PY_STUBS
  ${SP_PY_OUT}/setupplanner/v1/setup_planner_pb2.py
  ${SP_PY_OUT}/setupplanner/v1/setup_planner_pb2_grpc.py
  ${SP_PY_OUT}/grpc/health/v1/health_pb2.py)
add_custom_command(
  OUTPUT ${SP_PY_STUBS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SP_PY_OUT}
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR} --python_out=${SP_PY_OUT}
    --grpc_python_out=${SP_PY_OUT} --plugin=protoc-gen-grpc_python=${SP_GRPC_PYTHON_PLUGIN}
    ${CMAKE_CURRENT_SOURCE_DIR}/setupplanner/v1/setup_planner.proto
  # Messages only: a grpc/ folder on sys.path cannot hold stubs next to the real grpc package,
  # so the test loads health_pb2.py by path and calls the method by name.
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR} --python_out=${SP_PY_OUT}
    ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto
  DEPENDS ${SP_PROTO_FILES}
  COMMENT "Generating Python gRPC stubs"
  VERBATIM)
add_custom_target(sp_proto_python DEPENDS ${SP_PY_STUBS})
set(SP_PROTO_PYTHON_DIR ${SP_PY_OUT} CACHE INTERNAL "Generated Python stubs")
