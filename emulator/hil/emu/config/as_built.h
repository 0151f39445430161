#pragma once
// The emulated unit as built: the nominal configuration plus seeded deviations of link
// masses, centres of mass, inertias, joint stiffness, friction, encoder offsets and disc
// error phases, and drive gain/offset. A controller built on the nominal URDF meets this
// model error, as it would on a real arm.
#include <vector>

#include "hil/emu/config/emulator_config.h"

namespace hil::emu {

struct AsBuilt {
  PlantModel plant;
  std::vector<DriveParams> drives;
  std::vector<EncoderParams> encoders;
};

AsBuilt applyAsBuilt(const EmulatorConfig& nominal);

}  // namespace hil::emu
