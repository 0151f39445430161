#pragma once
// Joint-space vectors with a fixed upper size: Eigen keeps them on the stack, so the
// control cycle never allocates (the SDK's type: hil_arm/types.h).
#include "hil/wire/frames.h"
#include "hil_arm/types.h"

namespace hil {

using JointVector = hil_arm::JointVector;

}  // namespace hil
