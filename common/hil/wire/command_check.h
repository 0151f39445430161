#pragma once
// The checks every drive command passes before anything of it reaches the physics:
// joint count, finite voltages within the accepted range, a sequence number newer than
// the last one. Shared by the emulator core and the fuzz target of the decode path.
#include <cstdint>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil {

bool checkCommand(const DriveCommandFrame& command, int joint_count, double range_v,
                  uint64_t last_sequence, WireError& error);

}  // namespace hil
