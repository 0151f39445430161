# The drive SDK (docs/SDK.md): libhil_arm, a shared library with the public headers of
# include/hil_arm/ (the only ones installed) and, inside it, the whole shared code of the
# project (common/, the generated protocol): hil-controller and every other program link
# it, so that one client-side implementation of the protocol exists.
add_library(hil_arm SHARED
  src/hil/sdk/robot.cpp
  src/hil/sdk/model.cpp
  src/hil/sdk/session.cpp
  src/hil/sdk/stop_signals.cpp
  src/hil/sdk/fault_text.cpp
  src/hil/sdk/handshake_reply.cpp
  src/hil/sdk/zmq_drive_link.cpp
  src/hil/sdk/shm_drive_link.cpp
  src/hil/sdk/drive_link_factory.cpp)
set_target_properties(hil_arm PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                                         LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(hil_arm
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hil_arm
  PUBLIC Eigen3::Eigen
  PRIVATE hil_common_objects hil_proto hil_warnings urdfdom::urdfdom_model Threads::Threads)

# What the project's own programs and tests link: libhil_arm and the private headers.
add_library(hil_common INTERFACE)
target_include_directories(hil_common INTERFACE ${CMAKE_SOURCE_DIR}/common
  ${CMAKE_CURRENT_SOURCE_DIR}/src $<TARGET_PROPERTY:hil_proto,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(hil_common INTERFACE hil_arm cppzmq Eigen3::Eigen yaml-cpp
                                           protobuf::libprotobuf)

# The installed package: hil_arm::drive, hil_arm::model and hil_arm::session, one library.
foreach(part drive model session)
  add_library(hil_arm_${part} INTERFACE)
  target_link_libraries(hil_arm_${part} INTERFACE hil_arm)
  set_target_properties(hil_arm_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()

# `cmake --install build --prefix P`: the library, the public headers, the CMake package
# and the pkg-config file (relative to where it lands, so any prefix works), the module.
install(TARGETS hil_arm hil_arm_drive hil_arm_model hil_arm_session EXPORT hil_armTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION include)
install(DIRECTORY include/hil_arm DESTINATION include)
install(EXPORT hil_armTargets NAMESPACE hil_arm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hil_arm)
include(CMakePackageConfigHelpers)
set(HIL_DATA_INSTALL_DIR share/hil-arm)
configure_package_config_file(cmake/hil_armConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hil_armConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hil_arm PATH_VARS HIL_DATA_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hil_armConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hil_armConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hil_armConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hil_arm)
file(RELATIVE_PATH HIL_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(cmake/hil-arm-drive.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hil-arm-drive.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hil-arm-drive.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(NOT HIL_MINIMAL)
  # Python: _hil_arm (hil_arm.drive, hil_arm.model), for Debian's /usr/bin/python3, beside
  # the generated protocol modules in build/python (and in share/hil-arm/python installed).
  if(EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 REQUIRED CONFIG)
  pybind11_add_module(_hil_arm python/hil_arm_native.cpp)
  target_link_libraries(_hil_arm PRIVATE hil_arm hil_warnings)
  set_target_properties(_hil_arm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                                            INSTALL_RPATH "$ORIGIN/../../../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS _hil_arm LIBRARY DESTINATION share/hil-arm/python)
endif()
