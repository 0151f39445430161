#pragma once
// An shm:// drive server (the real DriveServer over an emulator core) serving on its own
// thread, for the transport's tests in one process: the client side is the real
// ShmDriveLink over the real socket and segment.
#include <unistd.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "hil/drive/drive_server.h"
#include "hil/drive/shm_drive_transport.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"

namespace hil::test {

inline std::string uniqueShmEndpoint(const std::string& what) {
  static int counter = 0;
  return "shm://hil-test-" + std::to_string(getpid()) + "-" + std::to_string(++counter) + "-" +
         what;
}

struct ShmServer {
  explicit ShmServer(const std::string& endpoint, uid_t own_uid = ::getuid(),
                     const std::string& config = "/configs/emulator/planar_2link.yaml")
      : core(emu::loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + config)),
        transport(endpoint, own_uid),
        server(transport, core) {
    transport.setReceiveTimeout(std::chrono::milliseconds(2));
  }
  void start() {
    thread = std::thread([this] {
      while (!stop.load()) server.drain(true);
    });
  }
  void halt() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  ~ShmServer() { halt(); }

  emu::EmulatorCore core;
  drive::ShmDriveTransport transport;
  drive::DriveServer server;
  std::atomic<bool> stop{false};
  std::thread thread;
};

}  // namespace hil::test
