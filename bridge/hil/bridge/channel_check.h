#pragma once
// hil-bridge --check: the wiring checked with the drives off. Writes the safe state
// (0 V on every analog output, enable off, brakes on), then reads every encoder and the
// e-stop input over `periods` periods, and reports per joint its channels, the counts
// and how much they moved (a joint at rest with its brake on should not move: a count
// that runs means a noisy or mis-wired encoder). Returns 0 when every read succeeded
// and the e-stop chain is closed, 1 otherwise.
#include <cstdio>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/io_backend.h"

namespace hil::bridge {

int checkChannels(const BridgeConfig& config, IoBackend& io, int periods, std::FILE* out);

}  // namespace hil::bridge
