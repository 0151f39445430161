find_package(nlohmann_json REQUIRED)
add_library(hil_client_core STATIC
  hilctl/contour_error.cpp
  hilctl/controller_log.cpp
  hilctl/tracker_frame_fit.cpp
  hilctl/tracker_calibration_run.cpp
  hilctl/stiffness_experiment.cpp
  hilctl/recording_reader.cpp
  hilctl/recording_tools.cpp
  hilctl/truth_recorder.cpp
  hilctl/private_daemon.cpp
  hilctl/experiment_session.cpp
  hilctl/circle_experiment.cpp
  hilctl/tau_sweep_experiment.cpp
  hilctl/path_samples.cpp
  hilctl/abdob_experiment.cpp
  hilctl/dff_ctc_experiment.cpp
  hilctl/watch_frame.cpp
  hilctl/run_progress.cpp)
target_include_directories(hil_client_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_client_core PUBLIC hil_common nlohmann_json::nlohmann_json PRIVATE hil_warnings)

add_executable(hilctl hilctl/main.cpp hilctl/verbs.cpp hilctl/session_verbs.cpp
  hilctl/wrench_verb.cpp hilctl/tool_verbs.cpp hilctl/experiment_verb.cpp
  hilctl/output_folder.cpp
  hilctl/watch_verb.cpp hilctl/campaign_verb.cpp hilctl/mcap_export.cpp)
target_link_libraries(hilctl PRIVATE hil_client_core hil_version CLI11::CLI11 hil_warnings)
# GCC 12 reports false maybe-uninitialized warnings inside nlohmann::json's iterators
# when they are inlined into main (a known GCC 12 issue); not in our code.
target_compile_options(hilctl PRIVATE -Wno-maybe-uninitialized)
if(NOT HIL_MINIMAL)
  add_subdirectory(web)
endif()
