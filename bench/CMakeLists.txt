# File by file: test and benchmark files share helper names in their anonymous namespaces.
set(CMAKE_UNITY_BUILD OFF)
add_compile_definitions(HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(hil-bench hil_bench.cpp bench_support.cpp session_load.cpp soak.cpp proc_sample.cpp
                         shm_ping_pong.cpp zmq_baseline.cpp shm_baseline.cpp)
target_link_libraries(hil-bench PRIVATE hil_emulator_core hil_controller_core CLI11::CLI11 hil_warnings)
# The pyzmq half of the bare ZeroMQ limit (zmq_baseline.py) reads build/python.
add_dependencies(hil-bench hil_proto_python)
# The bridge loop's overhead per period (everything but the back end's I/O).
add_executable(hil-bridge-bench bridge_overhead.cpp)
target_link_libraries(hil-bridge-bench PRIVATE hil_bridge_core hil_warnings)
# The C++ example of the drive SDK as it is (examples/cpp/joint_pd), for `hil-bench sdk`.
add_executable(hil-example-joint-pd ${CMAKE_SOURCE_DIR}/examples/cpp/joint_pd/main.cpp)
target_link_libraries(hil-example-joint-pd PRIVATE hil_arm)
target_compile_definitions(hil-example-joint-pd PRIVATE
  HIL_ARM_DEFAULT_URDF="${CMAKE_SOURCE_DIR}/configs/robots/dobdpf_5dof.urdf")
add_dependencies(hil-bench hil-example-joint-pd _hil_arm)
