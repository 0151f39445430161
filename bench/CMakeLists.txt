add_compile_definitions(HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(hil-bench hil_bench.cpp bench_support.cpp session_load.cpp soak.cpp proc_sample.cpp
                         shm_ping_pong.cpp)
target_link_libraries(hil-bench PRIVATE hil_emulator_core hil_controller_core CLI11::CLI11 hil_warnings)
# The bridge loop's overhead per period (everything but the back end's I/O).
add_executable(hil-bridge-bench bridge_overhead.cpp)
target_link_libraries(hil-bridge-bench PRIVATE hil_bridge_core hil_warnings)
