# BULLET_LIBRARIES names BulletInverseDynamics-float64, which Debian does not ship; we
# link the three libraries the plant uses.
# The emulator core is a library so that tests and benchmarks drive it without sockets.
add_library(hil_emulator_core STATIC
  hil/emu/config/emulator_config.cpp
  hil/emu/config/as_built.cpp
  hil/emu/plant/arm_plant.cpp
  hil/emu/plant/rigid_joints.cpp
  hil/emu/sensors/tracker.cpp
  hil/emu/sensors/field_distortion.cpp
  hil/emu/sensors/sensor_factory.cpp
  hil/emu/sensors/accelerometer.cpp
  hil/emu/faults/sensor_fault_stage.cpp
  hil/emu/drives/drive_network.cpp
  hil/emu/drives/drive_path.cpp
  hil/emu/sensors/instruments.cpp
  hil/emu/server/session_scenario.cpp
  hil/emu/faults/fault_injector.cpp
  hil/emu/server/emulator_core.cpp
  hil/emu/server/emulator_core_snapshot.cpp
  hil/emu/server/session_job.cpp
  hil/emu/server/session_service.cpp
  hil/emu/server/daemon.cpp
  hil/emu/server/recorder.cpp
  hil/emu/server/telemetry.cpp)
target_include_directories(hil_emulator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(hil_emulator_core SYSTEM PUBLIC ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_compile_definitions(hil_emulator_core PUBLIC ${BULLET_DEFINITIONS})
target_link_libraries(hil_emulator_core
  PUBLIC hil_common BulletDynamics-float64 BulletCollision-float64 LinearMath-float64
  PRIVATE hil_warnings)

add_executable(hil-emulator main.cpp)
target_link_libraries(hil-emulator PRIVATE hil_emulator_core hil_version CLI11::CLI11 hil_warnings)
