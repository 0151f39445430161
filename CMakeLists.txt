cmake_minimum_required(VERSION 3.25)
project(hil_arm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(HIL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# scripts/main.sh's build: the three programs an experiment runs and the library they
# share, without the test tools, hil-bridge (libcomedi), the live view (node) and the
# Python module (pybind11). scripts/setup.sh builds everything.
option(HIL_MINIMAL "Only hil-emulator, hil-controller, hilctl and libhil_arm" OFF)
# Unity builds of the libraries and programs (tests, benchmarks and generated protobuf
# code are built file by file): most of a file's compile time is parsing the same
# headers (CLI11, nlohmann::json, protobuf, Eigen, Bullet); batching cut the main job's
# build from 3 min 50 s to 2 min 5 s on 2 cores. File-local names must then be unique
# within a target, which every build (and so CI) checks.
option(HIL_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${HIL_UNITY_BUILD})
if(HIL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# All binaries in one folder so that hilctl finds hil-emulator and hil-controller beside itself;
# the SDK's shared library in lib/ beside it, found by the installed programs as $ORIGIN/../lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(cppzmq REQUIRED)
find_package(Protobuf REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
if(NOT HIL_MINIMAL)
  find_package(GTest REQUIRED)
endif()
# Double precision Bullet: the plain BulletConfig finds the float libraries (BULLET-NOTES).
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)

# Warnings as errors on our own code only (generated protobuf code is compiled without them).
add_library(hil_warnings INTERFACE)
# GCC's -Wsubobject-linkage is off because a unity batch #includes the sources: GCC then
# takes a class with a file-local member (drive_codec.cpp's arena, arm_plant.cpp's frames)
# for one defined in a header. Clang (the fuzz build) has no such warning.
target_compile_options(hil_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion -Werror
                                              $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)

# The programs find their configs and Python files at run time (common/hil/util/data_dir.h)
# in <bin>/../share/hil-arm: in the build tree that folder links to the source tree with
# relative links (a moved or copied tree keeps using its own files); `cmake --install`
# copies them. Only tests and benchmarks know the source folder (HIL_SOURCE_DIR).
set(HIL_DATA_DIR ${CMAKE_BINARY_DIR}/share/hil-arm)
file(MAKE_DIRECTORY ${HIL_DATA_DIR})
foreach(link configs:configs python:client/python)
  string(REPLACE ":" ";" pair ${link})
  list(GET pair 0 name)
  list(GET pair 1 target)
  file(RELATIVE_PATH rel ${HIL_DATA_DIR} ${CMAKE_SOURCE_DIR}/${target})
  file(CREATE_LINK ${rel} ${HIL_DATA_DIR}/${name} SYMBOLIC)
endforeach()

# `--version` of the three programs: the project version and, when the source is a git
# checkout, `git describe` at configure time. Only the mains include it (hil_version).
set(HIL_VERSION_STRING "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --tags --dirty
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE HIL_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  if(git_rc EQUAL 0 AND HIL_GIT_DESCRIBE)
    string(APPEND HIL_VERSION_STRING " (git ${HIL_GIT_DESCRIBE})")
  endif()
endif()
configure_file(common/hil/version.h.in ${CMAKE_BINARY_DIR}/generated/hil/version.h @ONLY)
add_library(hil_version INTERFACE)
target_include_directories(hil_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

# The libFuzzer build (scripts/fuzz.sh): clang, coverage on everything it compiles, only
# the protocol, the shared library and the fuzz target.
option(HIL_FUZZ "Build only the libFuzzer target of the decode-and-validate path (clang)" OFF)
if(HIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HIL_FUZZ needs clang: cmake -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(proto)
  add_subdirectory(common)
  add_subdirectory(sdk)
  add_subdirectory(tests/fuzz)
  return()
endif()

enable_testing()
add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(sdk)
add_subdirectory(emulator)
add_subdirectory(controller)
add_subdirectory(client)
install(TARGETS hil-emulator hil-controller hilctl RUNTIME DESTINATION bin)
if(NOT HIL_MINIMAL)
  add_subdirectory(bridge)
  add_subdirectory(tests)
  add_subdirectory(bench)
  install(TARGETS hil-bridge RUNTIME DESTINATION bin)
endif()
install(DIRECTORY configs/ DESTINATION share/hil-arm/configs)
install(DIRECTORY client/python/ DESTINATION share/hil-arm/python
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/hil DESTINATION share/hil-arm/python)
