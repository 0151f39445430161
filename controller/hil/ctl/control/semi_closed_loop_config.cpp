#include "hil/ctl/control/semi_closed_loop_config.h"

#include <cmath>

namespace hil::ctl {
namespace {

JointGains readGains(const YamlReader& j) {
  j.onlyKeys(
      {"kp", "kv", "ki", "integrator_limit_nm", "stiffness_nm_per_rad", "rotor_inertia_kgm2"});
  JointGains g;
  g.kp = j.number("kp", 0.0, 1e4);
  g.kv = j.number("kv", 0.0, 1e6);
  g.ki = j.number("ki", 0.0, 1e8);
  g.integrator_limit = j.number("integrator_limit_nm", 0.0, 1e5, 50.0);
  g.stiffness = j.number("stiffness_nm_per_rad", 1.0, 1e9, 1e9);  // rigid: as good as infinite
  g.rotor_inertia = j.number("rotor_inertia_kgm2", 0.0, 1.0, 0.0);
  return g;
}

// The stiffness identified by `hilctl experiment stiffness` replaces the joints' figures.
void readIdentifiedStiffness(const std::string& file, std::vector<JointGains>& gains) {
  const YamlReader id = YamlReader::load(file);
  id.onlyKeys({"stiffness_nm_per_rad", "configured_nm_per_rad", "identified_by"});
  const YAML::Node k = id.node()["stiffness_nm_per_rad"];
  if (!k.IsSequence() || k.size() != gains.size()) {
    id.fail("stiffness_nm_per_rad",
            "needs one entry per joint (" + std::to_string(gains.size()) + ")");
  }
  for (size_t i = 0; i < gains.size(); ++i) {
    if (k[i].IsNull()) continue;  // not identified: the joint keeps its figure
    const double v = k[i].as<double>(0.0);
    if (!std::isfinite(v) || v < 1.0 || v > 1e9) {
      id.fail("stiffness_nm_per_rad", "entry " + std::to_string(i + 1) +
                                          " must be a stiffness in [1, 1e9] N m/rad or null");
    }
    gains[i].stiffness = v;
  }
}

}  // namespace

SemiClosedLoopConfig readSemiClosedLoop(const YamlReader& root, size_t n) {
  SemiClosedLoopConfig c;
  c.options.velocity_filter_hz = root.number("velocity_filter_hz", 1.0, 1e5, 200.0);
  if (root.has("feedforward")) {
    const YamlReader ff = root.child("feedforward");
    ff.onlyKeys({"dynamics", "deflection_compensation", "velocity"});
    c.options.dynamics_feedforward = ff.boolean("dynamics", true);
    c.options.deflection_compensation = ff.boolean("deflection_compensation", true);
    c.options.velocity_feedforward = ff.boolean("velocity", true);
  }
  const auto joints = root.list("joints");
  if (joints.size() != n)
    root.fail("joints", "needs one entry per URDF joint (" + std::to_string(n) + ")");
  for (const YamlReader& j : joints) c.gains.push_back(readGains(j));
  if (root.has("identified_stiffness"))
    readIdentifiedStiffness(root.path("identified_stiffness"), c.gains);
  return c;
}

JointVector deflectedLinkAngles(const RigidBodyModel& model, const SemiClosedLoopConfig& c,
                                const JointVector& q_motor) {
  JointVector q_link = q_motor;
  if (!c.options.deflection_compensation) return q_link;
  for (int it = 0; it < 3; ++it) {
    const JointVector g = model.gravityTorque(q_link);
    for (int i = 0; i < q_link.size(); ++i) {
      q_link(i) = q_motor(i) - g(i) / c.gains[static_cast<size_t>(i)].stiffness;
    }
  }
  return q_link;
}

std::vector<double> gearRatios(const HandshakeInfo& drive) {
  std::vector<double> gears;
  for (const auto& j : drive.joints) gears.push_back(j.gear_ratio);
  return gears;
}

}  // namespace hil::ctl
