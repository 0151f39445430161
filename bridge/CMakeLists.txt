# hil-bridge: the shared drive server (common/hil/drive) over real I/O. The Comedi back
# end is a library of its own, linked with Debian's libcomedi in hil-bridge and with the
# fake of the Comedi C API in its tests (the link seam).
find_path(COMEDI_INCLUDE_DIR comedilib.h REQUIRED)
find_library(COMEDI_LIBRARY comedi REQUIRED)
find_library(MATH_LIBRARY m REQUIRED)

add_library(hil_bridge_core STATIC
  hil/bridge/config/bridge_config.cpp
  hil/bridge/io/fake_backend.cpp
  hil/bridge/hardware_drive.cpp
  hil/bridge/channel_check.cpp
  hil/bridge/bridge_session.cpp
  hil/bridge/bridge_cycle.cpp
  hil/bridge/bridge_loop.cpp)
target_include_directories(hil_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_bridge_core PUBLIC hil_common PRIVATE hil_warnings)

# comedi_* symbols unresolved: the program brings libcomedi, the tests the fake.
add_library(hil_bridge_comedi STATIC hil/bridge/io/comedi_backend.cpp)
target_include_directories(hil_bridge_comedi SYSTEM PUBLIC ${COMEDI_INCLUDE_DIR})
target_link_libraries(hil_bridge_comedi PUBLIC hil_bridge_core PRIVATE hil_warnings)

add_executable(hil-bridge main.cpp)
target_link_libraries(hil-bridge PRIVATE hil_bridge_comedi ${COMEDI_LIBRARY} ${MATH_LIBRARY}
                                         hil_version CLI11::CLI11 hil_warnings)
