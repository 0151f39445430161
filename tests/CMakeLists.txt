# File by file: test and benchmark files share helper names in their anonymous namespaces.
set(CMAKE_UNITY_BUILD OFF)
add_compile_definitions(HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)

# Every test binary writes its files through scratchPath() and cleans them up after a pass.
add_library(hil_test_scratch OBJECT support/scratch.cpp)
target_include_directories(hil_test_scratch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hil_test_scratch PUBLIC GTest::gtest hil_warnings)

# Unit tests: components without sockets.
add_executable(hil_unit_tests
  unit/test_paper_ik.cpp
  unit/test_rigid_body_model.cpp
  unit/test_numeric_ik.cpp
  unit/test_velocity_profiler.cpp
  unit/test_path_program.cpp
  unit/test_reference_stream.cpp
  unit/test_drive_and_encoder.cpp
  unit/test_tracker.cpp
  unit/test_arm_plant.cpp
  unit/test_drive_train_errors.cpp
  unit/test_rigid_joints.cpp
  unit/test_acceleration_observer.cpp
  unit/test_computed_torque.cpp
  unit/test_emulator_core.cpp
  unit/test_emulator_core_snapshot.cpp
  unit/test_config_errors.cpp
  unit/test_contour_error.cpp
  unit/test_drive_codec.cpp
  unit/test_session_convert.cpp
  unit/test_disturbance_observer.cpp
  unit/test_wrench.cpp
  unit/test_tracker_sensing.cpp
  unit/test_fault_injector.cpp
  unit/test_endpoint_address.cpp
  unit/test_socket_factory.cpp
  unit/test_handshake_refusal.cpp
  unit/test_accelerometer.cpp
  unit/test_control_cycle.cpp
  unit/test_cycle_log.cpp
  unit/test_robot.cpp
  unit/test_drive_network.cpp
  unit/test_drive_path.cpp
  unit/test_drive_watchdog.cpp
  unit/test_feedback_delay_line.cpp
  unit/test_sensor_fault_stage.cpp
  unit/test_session_scenario.cpp
  unit/test_event_log.cpp
  unit/test_watch_frame.cpp
  unit/test_run_progress.cpp
  unit/test_recorder.cpp
  unit/test_shm_transport.cpp)
target_link_libraries(hil_unit_tests PRIVATE hil_emulator_core hil_controller_core hil_client_core
                                             GTest::gtest_main hil_test_scratch hil_warnings)
target_compile_definitions(hil_unit_tests PRIVATE HIL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(hil_unit_tests DISCOVERY_TIMEOUT 60)

# The cyclic path must not allocate: its own binary, because it replaces operator new.
add_executable(hil_allocation_tests unit/test_no_allocation.cpp unit/allocation_counter.cpp)
target_include_directories(hil_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(hil_allocation_tests PRIVATE hil_emulator_core hil_controller_core
                                                   GTest::gtest_main hil_test_scratch hil_warnings)
gtest_discover_tests(hil_allocation_tests DISCOVERY_TIMEOUT 60)

# Integration tests: the real daemon, controller and hilctl as processes over sockets.
add_executable(hil_integration_tests
  integration/test_daemon_bad_input.cpp
  integration/test_circle_experiment.cpp
  integration/test_recording_and_telemetry.cpp
  integration/test_recording_limits.cpp
  integration/test_fault_injection.cpp
  integration/test_access_control.cpp
  integration/test_session_isolation.cpp
  integration/test_second_arm.cpp
  integration/test_abdob_experiment.cpp
  integration/test_dff_ctc_experiment.cpp
  integration/test_interruption.cpp
  integration/test_endpoint_claims.cpp
  integration/test_command_line.cpp
  integration/test_event_log.cpp
  integration/test_watch.cpp
  integration/test_installed_tree.cpp
  integration/test_bridge.cpp
  integration/test_shm_drive.cpp
  integration/test_shm_hostile_peers.cpp
  integration/test_channel_confusion.cpp
  integration/test_log_on_a_full_disk.cpp
  integration/test_lease_handover.cpp
  integration/test_sdk_examples.cpp)
target_include_directories(hil_integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_link_libraries(hil_integration_tests PRIVATE hil_client_core GTest::gtest_main hil_test_scratch hil_warnings)
target_compile_definitions(hil_integration_tests PRIVATE
  HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HIL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HIL_BUILD_DIR="${CMAKE_BINARY_DIR}" HIL_CMAKE="${CMAKE_COMMAND}")
add_dependencies(hil_integration_tests hil-emulator hil-controller hilctl hil-bridge _hil_arm)
gtest_discover_tests(hil_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Realtime runs on the wall clock: alone, so that other tests do not starve them.
add_executable(hil_realtime_tests integration/test_realtime_and_failures.cpp)
target_link_libraries(hil_realtime_tests PRIVATE hil_client_core GTest::gtest_main hil_test_scratch hil_warnings)
target_include_directories(hil_realtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_compile_definitions(hil_realtime_tests PRIVATE
  HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HIL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HIL_BUILD_DIR="${CMAKE_BINARY_DIR}" HIL_CMAKE="${CMAKE_COMMAND}")
add_dependencies(hil_realtime_tests hil-emulator hil-controller hilctl)
gtest_discover_tests(hil_realtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)

# The Python client (client/python/hil_arm) against a real daemon, on Debian's python3.
add_test(NAME python.ClientEndToEnd COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_client.py)
set_tests_properties(python.ClientEndToEnd PROPERTIES TIMEOUT 900
  ENVIRONMENT "HIL_BUILD_DIR=${CMAKE_BINARY_DIR}")
# Telemetry captures of any length in bounded memory (a publisher of its own, and a daemon).
add_test(NAME python.Capture COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_capture.py)
set_tests_properties(python.Capture PROPERTIES TIMEOUT 300
  ENVIRONMENT "HIL_BUILD_DIR=${CMAKE_BINARY_DIR}")
# The experiments' plots on made-up results (no daemon).
add_test(NAME python.Plots COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plots.py)
set_tests_properties(python.Plots PROPERTIES TIMEOUT 120)
# Campaigns (hil_arm.campaign) on Dask: sequential against a LocalCluster of 2, against a
# dask-scheduler and two dask-worker processes on loopback, a killed worker, --resume.
# Label `orchestration`: Python (or node) driving many whole experiments; the sanitizer run
# leaves them out (they add no C++ path the integration tests do not run, at many times
# the cost under ASan).
foreach(case SequentialReference LocalClusterOfTwo SchedulerAndWorkersOnLoopback
        ResumeAfterAnInterrupt RefusedCampaigns ThroughHilctl)
  add_test(NAME python.Campaign.${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_campaign.py ${case})
  set_tests_properties(python.Campaign.${case} PROPERTIES TIMEOUT 900
    ENVIRONMENT "HIL_BUILD_DIR=${CMAKE_BINARY_DIR}" LABELS orchestration)
endforeach()
# A recording made before snapshot format 2 (hil-emulator at 89db1ad: the DOB-DPF arm
# under the conventional law for 0.2 s, commands lost and feedback delayed by a fault
# schedule from 10 ms on) replays bit for bit from its format-1 snapshot: old recordings
# stay readable. (An elastic arm: rigid arms have stepped by Verlet since, not Euler.)
add_test(NAME replay.SnapshotFormat1
  COMMAND $<TARGET_FILE:hilctl> replay tests/data/recording_format1_dobdpf.hilrec --json
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(replay.SnapshotFormat1 PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "\"bit_identical\":true.*\"restored_from_snapshot\":true")

# The folders of each room as layers: no include arrow runs back up (scripts/check-layers.py).
foreach(room Common:common/hil Emulator:emulator/hil/emu Controller:controller/hil/ctl
        Bridge:bridge/hil/bridge)
  string(REPLACE ":" ";" parts ${room})
  list(GET parts 0 name)
  list(GET parts 1 folder)
  add_test(NAME layers.${name}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check-layers.py ${CMAKE_SOURCE_DIR}/${folder})
  set_tests_properties(layers.${name} PROPERTIES TIMEOUT 60)
endforeach()
# The README's generated tables (scripts/readme_tables.py) against a fresh run: fails when
# they are behind the code. Not under the sanitizers: an unoptimised build may round a
# figure's last digit differently.
add_test(NAME readme.Tables COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/readme_tables.py --check)
set_tests_properties(readme.Tables PROPERTIES TIMEOUT 600
  ENVIRONMENT "HIL_BUILD_DIR=${CMAKE_BINARY_DIR}" LABELS orchestration)

# hil-bridge without a board: its drive interface, loop and config on the fake back end.
add_executable(hil_bridge_tests
  bridge/test_hardware_drive.cpp
  bridge/test_bridge_config.cpp
  bridge/test_bridge_loop.cpp
  bridge/test_drive_server.cpp
  bridge/test_bridge_session.cpp)
target_include_directories(hil_bridge_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_link_libraries(hil_bridge_tests PRIVATE hil_bridge_core GTest::gtest_main hil_test_scratch hil_warnings)
gtest_discover_tests(hil_bridge_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The bridge's cyclic path must not allocate either: its own binary (operator new replaced).
add_executable(hil_bridge_allocation_tests bridge/test_bridge_no_allocation.cpp
                                           unit/allocation_counter.cpp)
target_include_directories(hil_bridge_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(hil_bridge_allocation_tests PRIVATE hil_bridge_core GTest::gtest_main hil_test_scratch
                                                          hil_warnings)
gtest_discover_tests(hil_bridge_allocation_tests DISCOVERY_TIMEOUT 60)

# The Comedi back end against the fake of comedilib's C API (the link seam: this binary
# links bridge/fake_comedi.cpp where hil-bridge links libcomedi).
add_executable(hil_comedi_tests bridge/test_comedi_backend.cpp bridge/fake_comedi.cpp)
target_link_libraries(hil_comedi_tests PRIVATE hil_bridge_comedi GTest::gtest_main hil_test_scratch hil_warnings)
gtest_discover_tests(hil_comedi_tests DISCOVERY_TIMEOUT 60)
