#pragma once
// The emulated arm: Bullet btMultiBody on the link side (double precision, fixed base,
// fixed substeps), motor sides and springs of elastic joints integrated beside it, the
// rotors of rigid joints as armature (rigid_joints.h), end stops beyond the URDF limits.
// A PlantModel plus engine scratch; each step reads a PlantState and writes the next
// one, and every query takes the state it answers for, so the state is separate and a
// run is reproducible bit for bit.
#include <Eigen/Geometry>
#include <memory>

#include "hil/emu/plant/end_stop.h"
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
  //! Motion of a point fixed on a link, in the robot base frame.
  struct PointMotion {
    Eigen::Vector3d position, velocity, acceleration;  // m, m/s, m/s^2
    Eigen::Matrix3d rotation;                          // the link's URDF frame -> base
  };

  // Throws PlantModelError (plant_model_error.h: the config key as data) for a model it
  // cannot step stably: "joint N: ..." (1-based) for an elastic joint too stiff for the
  // substep (its coupled rotor-link mode omega = sqrt(k (1/B + 1/J_link)) at q = 0 and at
  // home, omega h > 0.5) or an end stop too stiff or too damped for it; "plant: ..." for
  // a period_ns that is not substep x substeps_per_period; "link ...:" for a negative
  // principal moment.
  explicit ArmPlant(PlantModel model);
  ~ArmPlant();
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  const PlantModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  // Advances `state` by one control period (substeps_per_period substeps) and returns
  // the flange pose at its end.
  FlangeTruth step(const PlantInput& input, PlantState& state) const;

  // The queries answer for the state they are given; none depends on an earlier call
  // (the engine is scratch they load the state into, as MuJoCo's mjData is).

  // A state at rest in static equilibrium at link angles q: each elastic motor side is
  // wound up so that its spring holds the arm (and the payload) against gravity; each
  // rigid joint has phi = q and the motor torque that holds it.
  PlantState equilibrium(const JointArray& q, double payload_kg) const;

  // Torque each joint must carry to hold the arm still at the state's link angles.
  JointArray gravityTorque(const PlantState& state) const;

  FlangeTruth flange(const PlantState& state) const;
  // A point given in link `link`'s URDF frame, in the robot base frame, at the state's
  // link angles.
  Eigen::Vector3d pointOnLink(const PlantState& state, int link,
                              const Eigen::Vector3d& point_in_link) const;
  // Position, velocity, acceleration and orientation of a point given in link `link`'s
  // URDF frame (0-based, the link moved by joint `link`), from the state's q, qd, qdd by
  // the plant's own kinematics (an accelerometer subtracts gravity from it).
  PointMotion pointMotion(const PlantState& state, int link,
                          const Eigen::Vector3d& point_in_link) const;

  // The end stop in use at a joint (N m/rad, N m s/rad): the model's, or derived.
  double endStopStiffness(int joint) const {
    return end_stops_[static_cast<size_t>(joint)].stiffness;
  }
  double endStopDamping(int joint) const { return end_stops_[static_cast<size_t>(joint)].damping; }

 private:
  void buildBody();
  void setUpEndStopsAndCheckStability();
  JointArray linkSideInertia(const JointArray& q) const;
  void substep(const PlantInput& in, PlantState& s) const;
  void unlaggedTorques(const PlantInput& in, PlantState& s) const;
  void stepElastic(const PlantInput& in, PlantState& s) const;
  void evaluateElastic(const PlantInput& in, const PlantState& s, const JointArray& phid) const;
  void driveJoint(int i, const PlantInput& in, PlantState& s) const;
  void applyExternalForce(const PlantInput& in) const;
  void integrateRigid(const PlantInput& in) const;
  void stepRigid(const PlantInput& in, PlantState& s) const;
  void evaluateRigid(const PlantInput& in, const PlantState& s) const;
  void rigidColumns(const PlantInput& in) const;
  void kickRigid(const JointArray& from) const;
  void transmittedTorque(PlantState& s) const;
  // A vector of link `link`'s URDF frame in its Bullet frame (the principal axes).
  Eigen::Vector3d inBody(int link, const Eigen::Vector3d& v_in_link) const;
  void load(const PlantState& state) const;
  FlangeTruth flangeOfLoaded() const;
  void setPayload(double mass_kg) const;

  PlantModel model_;
  JointArray current_loop_gain_{};     // per substep: 1 - exp(-h / tau), 1 without a lag
  JointArray output_friction_band_{};  // rad/s: where the output friction is linear
  std::array<EndStop, kMaxJoints> end_stops_{};
  // Scratch only: every call loads the state it works on (const calls too).
  struct Engine;
  std::unique_ptr<Engine> engine_;
};

}  // namespace hil::emu
