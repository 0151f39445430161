#pragma once
// The checks every drive command passes before anything of it reaches the physics:
// joint count, the drives' own interface, finite voltages within the accepted range or
// digital torques within an INT16, a sequence number newer than the last one. Shared by
// the emulator core and the fuzz target of the decode path.
#include <cstdint>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil {

struct CommandLimits {
  int joint_count = 0;
  CommandInterface interface = CommandInterface::kAnalogVoltage;
  double range_v = 12.0;  // analog: accepted (the drive clamps at its limit inside it)
};

bool checkCommand(const DriveCommandFrame& command, const CommandLimits& limits,
                  uint64_t last_sequence, WireError& error);

}  // namespace hil
