# What emulator/, controller/, client/ and bridge/ share: plain frame types and their
# protobuf convert layer, socket set-up, the drive and session servers, the session
# client, the robot description and its model, config/YAML helpers. They never include
# each other's headers. Compiled once, into the SDK's shared library (sdk/: libhil_arm),
# which every program links through the `hil_common` target it defines.
add_library(hil_common_objects OBJECT
  hil/wire/command_check.cpp
  hil/wire/drive_codec.cpp
  hil/wire/drive_convert.cpp
  hil/wire/error_code.cpp
  hil/wire/channel_header.cpp
  hil/faults/fault_catalogue.cpp
  hil/faults/fault_schedule_file.cpp
  hil/net/socket_factory.cpp
  hil/net/curve_keys.cpp
  hil/net/endpoint_address.cpp
  hil/session/session_client.cpp
  hil/net/router_peer.cpp
  hil/net/dealer_frames.cpp
  hil/net/ipc_socket_files.cpp
  hil/net/handshake_watch.cpp
  hil/net/zap_handler.cpp
  hil/net/server_access.cpp
  hil/drive/event_log.cpp
  hil/drive/drive_server.cpp
  hil/drive/zmq_drive_channel.cpp
  hil/drive/drive_channel.cpp
  hil/drive/shm_endpoint.cpp
  hil/drive/shm_ring.cpp
  hil/drive/shm_segment.cpp
  hil/drive/shm_connect.cpp
  hil/drive/shm_drive_transport.cpp
  hil/drive/loop_clock.cpp
  hil/session/session_convert.cpp
  hil/session/request_convert.cpp
  hil/session/fault_convert.cpp
  hil/session/session_channel.cpp
  hil/session/server_status.cpp
  hil/session/session_client.cpp
  hil/robot/robot_description.cpp
  hil/model/rigid_body_model.cpp
  hil/robot/tracker_calibration.cpp
  hil/util/config_error.cpp
  hil/util/child_process.cpp
  hil/util/stop_signal_thread.cpp
  hil/util/data_dir.cpp
  hil/util/yaml_reader.cpp
  hil/util/yaml_shapes.cpp)
set_target_properties(hil_common_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hil_common_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${CMAKE_SOURCE_DIR}/sdk/include)
target_link_libraries(hil_common_objects
  PUBLIC hil_proto cppzmq Eigen3::Eigen yaml-cpp
  PRIVATE hil_warnings urdfdom::urdfdom_model)
