#pragma once
// Joint angles from motor-encoder counts, with the resolution and gear ratio the drive
// interface reported in its handshake: q = counts / CPR * 2 pi / N.
#include <cmath>

#include "hil/model/joint_vector.h"
#include "hil/wire/frames.h"

namespace hil::sdk {

inline JointVector jointAngles(const DriveFeedbackFrame& f, const HandshakeInfo& hs) {
  JointVector q(f.joint_count);
  for (int i = 0; i < f.joint_count; ++i) {
    const auto& j = hs.joints[static_cast<size_t>(i)];
    q(i) = static_cast<double>(f.encoder_counts[static_cast<size_t>(i)]) /
           static_cast<double>(j.encoder_counts_per_rev) * 2.0 * M_PI / j.gear_ratio;
  }
  return q;
}

}  // namespace hil::sdk
