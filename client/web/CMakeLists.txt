# hil-web (client/web): the page and the Foxglove protocol bridge (Python, on Debian's
# /usr/bin/python3), and the MCAP export (node, @mcap/core). scripts/setup.sh runs
# `npm ci` here first; this builds the page and the schemas into build/web and writes
# the launchers build/bin/hil-web and build/bin/hil-mcap-export.
find_program(HIL_NODE node REQUIRED)
set(WEB_OUT ${CMAKE_BINARY_DIR}/web)
set(WEB_SRC ${CMAKE_CURRENT_SOURCE_DIR})
set(FOXGLOVE_PROTOS foxglove/FrameTransforms.proto foxglove/FrameTransform.proto
                    foxglove/Vector3.proto foxglove/Quaternion.proto)
file(GLOB WEB_PAGE_SOURCES CONFIGURE_DEPENDS ${WEB_SRC}/page/*)
set(FOXGLOVE_PROTO_FILES)
foreach(p ${FOXGLOVE_PROTOS})
  list(APPEND FOXGLOVE_PROTO_FILES ${WEB_OUT}/proto/${p})
endforeach()
add_custom_command(OUTPUT ${WEB_OUT}/page/app.js ${FOXGLOVE_PROTO_FILES}
  COMMAND ${HIL_NODE} ${WEB_SRC}/build.mjs ${WEB_OUT}
  DEPENDS ${WEB_SRC}/build.mjs ${WEB_SRC}/package-lock.json ${WEB_PAGE_SOURCES}
  WORKING_DIRECTORY ${WEB_SRC}
  COMMENT "hil-web: bundling the page, generating the Foxglove schemas")

set(WEB_PY_FILES ${WEB_OUT}/python/hil/web/v1/robot_description_pb2.py)
foreach(p ${FOXGLOVE_PROTOS})
  string(REGEX REPLACE "\\.proto$" "_pb2.py" py ${p})
  list(APPEND WEB_PY_FILES ${WEB_OUT}/python/${py})
endforeach()
add_custom_command(OUTPUT ${WEB_PY_FILES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WEB_OUT}/python
  COMMAND protobuf::protoc -I ${WEB_OUT}/proto -I ${WEB_SRC}/proto --python_out=${WEB_OUT}/python
          ${FOXGLOVE_PROTOS} hil/web/v1/robot_description.proto
  DEPENDS ${FOXGLOVE_PROTO_FILES} ${WEB_SRC}/proto/hil/web/v1/robot_description.proto)
add_custom_target(hil_web ALL DEPENDS ${WEB_OUT}/page/app.js ${WEB_PY_FILES} hil_proto_python)

foreach(launcher hil-web hil-mcap-export)
  string(REPLACE "hil-" "" module ${launcher})
  string(REPLACE "-" "_" module ${module})
  configure_file(${WEB_SRC}/launcher.sh.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${launcher} @ONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                  WORLD_READ WORLD_EXECUTE)
  configure_file(${WEB_SRC}/launcher-installed.sh.in ${CMAKE_CURRENT_BINARY_DIR}/installed/${launcher}
                 @ONLY)
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/installed/${launcher} DESTINATION bin)
endforeach()

# An install is the whole tool: hil_web beside hil_arm, the bundled page, the web schemas'
# modules, and the MCAP writer with the node packages it runs on (@mcap/core and its own).
install(DIRECTORY ${WEB_SRC}/hil_web DESTINATION share/hil-arm/python PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${WEB_OUT}/page ${WEB_OUT}/python DESTINATION share/hil-arm/web)
install(FILES ${WEB_SRC}/mcap-writer.mjs ${WEB_SRC}/package.json DESTINATION share/hil-arm/web)
foreach(package @mcap/core @foxglove/crc heap-js tslib)
  get_filename_component(scope ${package} DIRECTORY)
  install(DIRECTORY ${WEB_SRC}/node_modules/${package}
          DESTINATION share/hil-arm/web/node_modules/${scope})
endforeach()

# Tests (node's test runner): the Foxglove protocol with @foxglove/ws-protocol, the page
# in Debian's chromium through playwright-core, the MCAP export round trip.
foreach(t protocol page mcap)
  add_test(NAME web.${t} COMMAND ${HIL_NODE} --test ${WEB_SRC}/test/${t}.test.mjs WORKING_DIRECTORY ${WEB_SRC})
  set_tests_properties(web.${t} PROPERTIES TIMEOUT 600
    ENVIRONMENT "HIL_SOURCE_DIR=${CMAKE_SOURCE_DIR};HIL_BUILD_DIR=${CMAKE_BINARY_DIR}"
    LABELS orchestration)  # node driving whole runs: not in the sanitizer run (tests/)
endforeach()
