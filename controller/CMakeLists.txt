# The controller never links Bullet and never includes the emulator's headers; its drive
# side is the SDK (sdk/: hil_arm::Robot).
add_library(hil_controller_core STATIC
  hil/ctl/kinematics/paper_ik.cpp
  hil/ctl/kinematics/numeric_ik.cpp
  hil/ctl/trajectory/velocity_profiler.cpp
  hil/ctl/trajectory/path_program.cpp
  hil/ctl/trajectory/interpolator.cpp
  hil/ctl/trajectory/pose_solver.cpp
  hil/ctl/trajectory/reference_stream.cpp
  hil/ctl/control/semi_closed_loop.cpp
  hil/ctl/control/semi_closed_loop_config.cpp
  hil/ctl/control/disturbance_observer.cpp
  hil/ctl/control/conventional_law.cpp
  hil/ctl/control/dob_dpf_law.cpp
  hil/ctl/control/tracker_fed_law.cpp
  hil/ctl/control/joint_pd_law.cpp
  hil/ctl/control/cartesian_pd.cpp
  hil/ctl/control/cartesian_pd_law.cpp
  hil/ctl/control/acceleration_observer.cpp
  hil/ctl/control/abdob_law.cpp
  hil/ctl/control/ctc_law.cpp
  hil/ctl/control/dff_law.cpp
  hil/ctl/control/law_factory.cpp
  hil/ctl/sensing/tracker_joint_sensor.cpp
  hil/ctl/config/controller_config.cpp
  hil/ctl/run/supervisor.cpp
  hil/ctl/run/cycle_log.cpp
  hil/ctl/run/control_cycle.cpp
  hil/ctl/run/run_summary.cpp
  hil/ctl/run/controller_run.cpp)
target_include_directories(hil_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_controller_core PUBLIC hil_common PRIVATE hil_warnings)

add_executable(hil-controller main.cpp)
target_link_libraries(hil-controller PRIVATE hil_controller_core hil_version CLI11::CLI11 hil_warnings)
