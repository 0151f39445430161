#pragma once
// Joint-space vectors with a fixed upper size: Eigen keeps them on the stack, so the
// control cycle never allocates.
#include <Eigen/Core>

#include "hil/wire/frames.h"

namespace hil::ctl {

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;

}  // namespace hil::ctl
