# proto: the kurmet.v1 gRPC contract and the Google / gRPC protos it uses, compiled once
# into kurmet_proto (server/ and clients/ link it), plus Python stubs for lab scripts.
#
# google/longrunning/operations.proto and google/rpc/status.proto are the real ones: Debian
# ships their sources only inside libgoogle-common-protos-java 1.16.0 (a jar with no
# dependencies; scripts/install-deps installs it), extracted here at configure time. That
# version predates google.rpc.ErrorInfo, so google/rpc/error_info.proto declares it as
# upstream does (same name and fields, hence the same type URL on the wire).
# grpc/health/v1/health.proto (client side of health checking) comes from grpc-proto.
find_file(KURMET_GOOGLE_COMMON_PROTOS_JAR NAMES proto-google-common-protos.jar
          PATHS /usr/share/java REQUIRED)
find_path(KURMET_GRPC_PROTO_DIR grpc/health/v1/health.proto PATHS /usr/share/grpc-proto REQUIRED)
find_program(KURMET_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)

set(googleapis_dir ${CMAKE_CURRENT_BINARY_DIR}/googleapis)
set(google_protos
  google/api/annotations.proto
  google/api/http.proto
  google/longrunning/operations.proto
  google/rpc/status.proto
)
if(NOT EXISTS ${googleapis_dir}/google/longrunning/operations.proto)
  file(ARCHIVE_EXTRACT INPUT ${KURMET_GOOGLE_COMMON_PROTOS_JAR} DESTINATION ${googleapis_dir}
       PATTERNS ${google_protos})
endif()

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(py_dir ${CMAKE_BINARY_DIR}/python)
file(MAKE_DIRECTORY ${gen_dir} ${py_dir})
set(protoc_path -I${CMAKE_CURRENT_SOURCE_DIR} -I${googleapis_dir} -I${KURMET_GRPC_PROTO_DIR}
    -I/usr/include)

# kurmet_protoc(<proto> <dir> GRPC|MESSAGES): C++ (and, for services, gRPC) code and the
# matching Python modules for one .proto; appends the C++ sources to kurmet_proto_sources.
set(kurmet_proto_sources)
set(kurmet_python_stubs)
function(kurmet_protoc proto root kind)
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(rel_dir ${proto} DIRECTORY)
  set(out ${gen_dir}/${rel_dir}/${stem}.pb.cc ${gen_dir}/${rel_dir}/${stem}.pb.h)
  set(py_out ${py_dir}/${rel_dir}/${stem}_pb2.py)
  set(args --cpp_out=${gen_dir} --python_out=${py_dir})
  if(kind STREQUAL "GRPC")
    list(APPEND out ${gen_dir}/${rel_dir}/${stem}.grpc.pb.cc ${gen_dir}/${rel_dir}/${stem}.grpc.pb.h)
    list(APPEND py_out ${py_dir}/${rel_dir}/${stem}_pb2_grpc.py)
    list(APPEND args --grpc_out=${gen_dir} --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
         --grpc_python_out=${py_dir} --plugin=protoc-gen-grpc_python=${KURMET_GRPC_PYTHON_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${out} ${py_out}
    COMMAND protobuf::protoc ${protoc_path} ${args} ${root}/${proto}
    DEPENDS ${root}/${proto} protobuf::protoc
    COMMENT "protoc ${proto}"
    VERBATIM)
  list(FILTER out INCLUDE REGEX "\\.cc$")
  set(kurmet_proto_sources ${kurmet_proto_sources} ${out} PARENT_SCOPE)
  set(kurmet_python_stubs ${kurmet_python_stubs} ${py_out} PARENT_SCOPE)
endfunction()

kurmet_protoc(google/api/http.proto ${googleapis_dir} MESSAGES)
kurmet_protoc(google/api/annotations.proto ${googleapis_dir} MESSAGES)
kurmet_protoc(google/rpc/status.proto ${googleapis_dir} MESSAGES)
kurmet_protoc(google/rpc/error_info.proto ${CMAKE_CURRENT_SOURCE_DIR} MESSAGES)
kurmet_protoc(google/longrunning/operations.proto ${googleapis_dir} GRPC)
kurmet_protoc(grpc/health/v1/health.proto ${KURMET_GRPC_PROTO_DIR} GRPC)
kurmet_protoc(kurmet/v1/robot_service.proto ${CMAKE_CURRENT_SOURCE_DIR} GRPC)
kurmet_protoc(kurmet/v1/tuner_service.proto ${CMAKE_CURRENT_SOURCE_DIR} GRPC)

# Generated code is not ours: no project warnings on it, and its headers are system headers
# for the code that includes them.
add_library(kurmet_proto STATIC ${kurmet_proto_sources})
# protoc gives every generated file the same file-scope names (schemas, ...): one file per
# translation unit.
set_target_properties(kurmet_proto PROPERTIES UNITY_BUILD OFF)
target_include_directories(kurmet_proto SYSTEM PUBLIC ${gen_dir})
target_link_libraries(kurmet_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# The Python stubs (build/python/...): built with everything else, used by clients/python.
add_custom_target(kurmet_python_stubs ALL DEPENDS ${kurmet_python_stubs})

# Client stubs of grpc.reflection.v1alpha, for the loopback tests only: libgrpc++_reflection
# registers these descriptors itself, so they must never be linked into a binary that also
# serves reflection (protobuf aborts at start-up on the duplicate symbols).
set(reflection_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen-reflection)
file(MAKE_DIRECTORY ${reflection_gen_dir})
set(reflection_proto grpc/reflection/v1alpha/reflection.proto)
set(reflection_out
  ${reflection_gen_dir}/grpc/reflection/v1alpha/reflection.pb.cc
  ${reflection_gen_dir}/grpc/reflection/v1alpha/reflection.pb.h
  ${reflection_gen_dir}/grpc/reflection/v1alpha/reflection.grpc.pb.cc
  ${reflection_gen_dir}/grpc/reflection/v1alpha/reflection.grpc.pb.h)
add_custom_command(
  OUTPUT ${reflection_out}
  COMMAND protobuf::protoc -I${KURMET_GRPC_PROTO_DIR} --cpp_out=${reflection_gen_dir}
          --grpc_out=${reflection_gen_dir}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          ${KURMET_GRPC_PROTO_DIR}/${reflection_proto}
  DEPENDS ${KURMET_GRPC_PROTO_DIR}/${reflection_proto}
  COMMENT "protoc ${reflection_proto} (test client only)"
  VERBATIM)
list(FILTER reflection_out INCLUDE REGEX "\\.cc$")
add_library(kurmet_reflection_client_proto STATIC ${reflection_out})
set_target_properties(kurmet_reflection_client_proto PROPERTIES UNITY_BUILD OFF)
target_include_directories(kurmet_reflection_client_proto SYSTEM PUBLIC ${reflection_gen_dir})
target_link_libraries(kurmet_reflection_client_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
