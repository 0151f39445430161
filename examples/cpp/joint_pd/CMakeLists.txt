# A controller of your own against the emulator or the real arm, built against an
# installed hil-arm (cmake -DCMAKE_PREFIX_PATH=<its prefix>).
cmake_minimum_required(VERSION 3.16)
project(joint_pd LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hil_arm REQUIRED)
add_executable(joint_pd main.cpp)
target_link_libraries(joint_pd PRIVATE hil_arm::drive hil_arm::model)
# The DOB-DPF arm of the installed data folder, unless --urdf names another.
target_compile_definitions(joint_pd PRIVATE
  HIL_ARM_DEFAULT_URDF="${hil_arm_DATA_DIR}/configs/robots/dobdpf_5dof.urdf")
