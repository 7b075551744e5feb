# Server tests: in-process servers on 127.0.0.1:0, plus a foreign client (Python grpcio).
add_library(sp_test_reflection_proto STATIC reflection_wire.proto)
target_link_libraries(sp_test_reflection_proto PUBLIC protobuf::libprotobuf)
target_include_directories(sp_test_reflection_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET sp_test_reflection_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

sp_test(server_test
  SOURCES server_mechanics_test.cc flag_spelling_test.cc upload_assembly_test.cc worker_pool_test.cc
  DEPS sp_server sp_cli core_mesh sp_test_reflection_proto)

# TLS, mutual TLS, tokens and per-client limits; certificates made by openssl at test time.
sp_test(server_secure_test
  SOURCES secure_server_test.cc
  DEPS sp_server sp_grpc_remote core_mesh sp_test_reflection_proto)

# ctest alone does not build: make the test's inputs part of building server_test.
add_dependencies(server_test sp_proto_python setup-planner-server)

sp_test(server_mhp_test
  SOURCES mhp_rpc_test.cc
  DEPS sp_server_production sp_server core_mhp)

sp_test(server_plan_test
  SOURCES plan_rpc_test.cc
  DEPS sp_server_production sp_server sp_cli core_plan core_render_page)
if(SP_HTML)
  target_compile_definitions(server_plan_test PRIVATE SP_HAVE_THREE_JS)
endif()

# Debian's python3-grpcio calls Plan and the health service of a real setup-planner-server
# (stubs generated at build time by protoc + grpc_python_plugin, proto/CMakeLists.txt).
add_test(NAME server_python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
    --server $<TARGET_FILE:setup-planner-server> --stubs ${SP_PROTO_PYTHON_DIR})
set_tests_properties(server_python_client PROPERTIES TIMEOUT 300)

# Every manifest (Dockerfile CMD, docker/compose.yaml, docker/k8s.yaml, docs/DEPLOY.md) starts the
# real server with its exact arguments, in both --flag V and --flag=V forms.
add_test(NAME server_manifests
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/manifest_test.py
    --server $<TARGET_FILE:setup-planner-server> --client $<TARGET_FILE:setup-planner>
    --source ${PROJECT_SOURCE_DIR})
set_tests_properties(server_manifests PROPERTIES TIMEOUT 300)

# STEP and 3MF through the service; the STEP child process is this build tree's worker.
sp_test(server_step_test
  SOURCES step_rpc_test.cc
  DEPS sp_server_production sp_server sp_cli core_cad core_plan core_render_page nlohmann_json::nlohmann_json)
if(SP_HTML)
  target_compile_definitions(server_step_test PRIVATE SP_HAVE_THREE_JS)
endif()
add_dependencies(server_step_test setup-planner-step-worker)

# examples/python_client.py (stubs generated from proto/ by the example itself) uploads a bundled
# part to a real server; its plan must be the in-process one.
add_test(NAME server_python_example
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_example_test.py
    --server $<TARGET_FILE:setup-planner-server> --client $<TARGET_FILE:setup-planner>
    --source ${PROJECT_SOURCE_DIR})
set_tests_properties(server_python_example PROPERTIES TIMEOUT 600)

# The CLI, the Python example and the server binary with TLS, mutual TLS and tokens (openssl makes
# the certificates at test time).
add_test(NAME server_python_secure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_secure_test.py
    --server $<TARGET_FILE:setup-planner-server> --client $<TARGET_FILE:setup-planner>
    --source ${PROJECT_SOURCE_DIR})
set_tests_properties(server_python_secure PROPERTIES TIMEOUT 600)

# A generated 1,000,000-face binary STL (50 MB) through plan --server on a 4 MiB message limit.
# Label heavy: the plain pass only (scripts/test.sh leaves it out of the sanitizer pass).
add_test(NAME server_upload_1m_faces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/upload_large_test.py
    --server $<TARGET_FILE:setup-planner-server> --client $<TARGET_FILE:setup-planner>)
set_tests_properties(server_upload_1m_faces PROPERTIES TIMEOUT 1800 LABELS heavy)
