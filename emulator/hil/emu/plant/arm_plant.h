#pragma once
// The emulated arm: Bullet btMultiBody on the link side (double precision, fixed base,
// fixed substeps), motor sides and springs integrated beside it. A PlantModel plus
// engine scratch; each step reads a PlantState and writes the next one, so the state
// is separate and a run is reproducible bit for bit.
#include <Eigen/Geometry>
#include <memory>

#include "hil/emu/plant/plant_model.h"
#include "hil/emu/plant/plant_state.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace hil::emu {

struct FlangeTruth {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // robot base frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

class ArmPlant {
 public:
  explicit ArmPlant(PlantModel model);
  ~ArmPlant();
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  const PlantModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  // Advances `state` by one control period (substeps_per_period substeps) and returns
  // the flange pose at its end.
  FlangeTruth step(const PlantInput& input, PlantState& state);

  // A state at rest in static equilibrium at link angles q: each motor side is wound up
  // so that its spring holds the arm (and the payload) against gravity.
  PlantState equilibrium(const JointArray& q, double payload_kg);

  // Torque each joint must carry to hold the arm still at the state's link angles.
  JointArray gravityTorque(const PlantState& state);

  FlangeTruth flange(const PlantState& state);
  // A point given in link `link`'s URDF frame, in the robot base frame, for the state the
  // last step() or flange() left in the engine.
  Eigen::Vector3d pointOnLink(int link, const Eigen::Vector3d& point_in_link) const;

 private:
  void load(const PlantState& state);
  FlangeTruth flangeOfLoaded();
  void setPayload(double mass_kg);

  PlantModel model_;
  JointArray current_loop_gain_{};  // per substep: 1 - exp(-h / tau), 1 without a lag
  struct Engine;
  std::unique_ptr<Engine> engine_;
  double payload_in_engine_ = -1.0;
};

}  // namespace hil::emu
