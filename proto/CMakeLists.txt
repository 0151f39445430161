# Generated protocol code stays in the build tree; only common/hil/wire includes it. Its
# objects go into libhil_arm (sdk/), once: a second copy in a process would register the
# same descriptors twice.
add_library(hil_proto OBJECT hil/v3/common.proto hil/v3/drive.proto hil/v3/telemetry.proto hil/v3/session.proto)
protobuf_generate(TARGET hil_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(hil_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hil_proto PUBLIC protobuf::libprotobuf)
# Not in batches: each generated file defines the same file-local tables (schemas, ...).
set_target_properties(hil_proto PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD OFF)
# The descriptor set lets Python clients and recordings carry the schema.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hil_v3.desc
  COMMAND protobuf::protoc --include_imports -I ${CMAKE_CURRENT_SOURCE_DIR}
          --descriptor_set_out=${CMAKE_CURRENT_BINARY_DIR}/hil_v3.desc
          hil/v3/common.proto hil/v3/drive.proto hil/v3/telemetry.proto hil/v3/session.proto
  DEPENDS hil/v3/common.proto hil/v3/drive.proto hil/v3/telemetry.proto hil/v3/session.proto)
add_custom_target(hil_proto_descriptor ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/hil_v3.desc)
# Python modules for client/python (hil_arm), in build/python/hil/v3.
set(HIL_PROTOS hil/v3/common.proto hil/v3/drive.proto hil/v3/telemetry.proto hil/v3/session.proto)
set(HIL_PY_OUT ${CMAKE_BINARY_DIR}/python)
set(HIL_PY_FILES)
foreach(p ${HIL_PROTOS})
  string(REGEX REPLACE "\\.proto$" "_pb2.py" py ${p})
  list(APPEND HIL_PY_FILES ${HIL_PY_OUT}/${py})
endforeach()
add_custom_command(OUTPUT ${HIL_PY_FILES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HIL_PY_OUT}
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR} --python_out=${HIL_PY_OUT} ${HIL_PROTOS}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${HIL_PROTOS})
add_custom_target(hil_proto_python ALL DEPENDS ${HIL_PY_FILES})
