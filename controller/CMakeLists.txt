# The controller never links Bullet and never includes the emulator's headers.
add_library(hil_controller_core STATIC
  model/dh_kinematics.cpp
  model/rigid_body_model.cpp
  trajectory/velocity_profiler.cpp
  trajectory/path_program.cpp
  control/semi_closed_loop.cpp
  control/disturbance_observer.cpp
  sensing/tracker_joint_sensor.cpp
  config/controller_config.cpp
  drive/drive_client.cpp
  run/control_loop.cpp)
target_include_directories(hil_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_controller_core PUBLIC hil_common PRIVATE hil_warnings)

add_executable(hil-controller main.cpp)
target_link_libraries(hil-controller PRIVATE hil_controller_core CLI11::CLI11 hil_warnings)
