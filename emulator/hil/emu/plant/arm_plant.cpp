#include "hil/emu/plant/arm_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hil/emu/plant/bristle_friction.h"
#include "hil/emu/plant/motor_side.h"
#include "hil/emu/plant/plant_model_error.h"
#include "hil/emu/plant/reducer.h"
#include "hil/emu/plant/rigid_joints.h"

namespace hil::emu {
namespace {

// Explicit coupling is stable for omega h < 2 (BULLET-NOTES); refuse beyond a quarter of
// that. Derived end stops sit at omega h = 0.2, critically damped: inside the limit of
// the damped scheme (omega h < 2 (sqrt(2) - 1) = 0.83 at critical damping) with margin.
constexpr double kMaxOmegaH = 0.5;
constexpr double kEndStopOmegaH = 0.2;

btVector3 bt(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btQuaternion bt(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
Eigen::Matrix3d eig(const btQuaternion& q) {
  const btMatrix3x3 m(q);
  Eigen::Matrix3d r;
  for (int a = 0; a < 3; ++a) r.row(a) = eig(m.getRow(a));
  return r;
}

// A solid cylinder about its z axis.
btVector3 cylinderInertia(double m, double r, double len) {
  const double side = m * (3.0 * r * r + len * len) / 12.0;
  return {side, side, 0.5 * m * r * r};
}

// A link's principal frame. btMultiBody takes a diagonal inertia in the link's own frame,
// so a full tensor becomes Bullet's link frame along its principal axes (det +1). A
// diagonal tensor keeps the URDF frame untouched, on exactly the arithmetic it had.
struct PrincipalAxes {
  Eigen::Vector3d moments;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns in the URDF link frame
  bool rotated = false;
};

PrincipalAxes principalAxes(const Eigen::Matrix3d& inertia) {
  PrincipalAxes p;
  p.moments = inertia.diagonal();
  if (inertia(0, 1) == 0.0 && inertia(0, 2) == 0.0 && inertia(1, 2) == 0.0 &&
      inertia(1, 0) == 0.0 && inertia(2, 0) == 0.0 && inertia(2, 1) == 0.0) {
    return p;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
  p.moments = es.eigenvalues();
  p.axes = es.eigenvectors();
  if (p.axes.determinant() < 0.0) p.axes.col(2) = -p.axes.col(2);
  p.rotated = true;
  return p;
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// The message begins "joint N:" (1-based) for a person; the key is the config's.
[[noreturn]] void refuse(int joint, const char* key, const std::string& what) {
  throw PlantModelError(joint, key, "joint " + std::to_string(joint + 1) + ": " + what);
}

// The rotor on its stuck bristles and the spring, stepped explicitly: omega h <= 0.5.
void checkBristles(int joint, const JointDriveTrain& j, double h) {
  if (j.errors.presliding <= 0.0) return;
  const double omega_h = std::sqrt((bristleStiffness(j) + j.stiffness) / j.reflectedInertia()) * h;
  if (omega_h > kMaxOmegaH) {
    refuse(joint, "presliding_rad",
           "presliding_rad " + fmt(j.errors.presliding) + " is too small for the substep of " +
               fmt(h) + " s (the rotor on its bristles: omega h = " + fmt(omega_h) +
               " > 0.5): use more substeps");
  }
}

// The output friction's linear band: at its slope F / band, h / J_link * slope <= 1/2
// keeps the explicit step stable; a configured band narrower than that is refused.
double outputFrictionBand(int joint, const JointDriveTrain& j, double h, double j_link) {
  const double narrowest = std::max(1e-9, 2.0 * j.errors.output_friction * h / j_link);
  const double band = j.errors.output_friction_band;
  if (band <= 0.0) return narrowest;
  if (band < narrowest) {
    refuse(joint, "output_friction_band_rad_s",
           "output_friction_band_rad_s " + fmt(band) + " is too narrow for the substep of " +
               fmt(h) + " s (output_friction_nm " + fmt(j.errors.output_friction) +
               " on a link of " + fmt(j_link) + " kg m^2 needs >= " + fmt(narrowest) +
               "): use more substeps or a wider band");
  }
  return band;
}

}  // namespace

// The multibody is stepped directly, as btMultiBodyDynamicsWorld does for a body with
// no contacts and no constraints (gravity as link forces, articulated-body accelerations
// applied to the velocities, then the positions), without the world's collision and
// island machinery, which costs more than the dynamics here.
struct ArmPlant::Engine {
  std::unique_ptr<btMultiBody> body;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  // calcAccelerationDeltasMultiDof: its own scratch, a unit joint torque, its answer.
  btAlignedObjectArray<btScalar> delta_r;
  btAlignedObjectArray<btVector3> delta_v;
  std::array<btScalar, 6 + kMaxJoints> unit_torque{}, delta{};
  int payload_link = 0;
  std::array<PrincipalAxes, kMaxJoints> frames{};
  RigidJointStep rigid;  // fixed per model but the velocities, the columns and the brakes
  RigidJointSolver solver;
  JointArray v_new{}, qdd{};
  // The elastic arm's leapfrog: link and motor-side velocities at the half step, the
  // smooth motor-side acceleration (drive less spring), its predicted velocity.
  JointArray v_half{}, phid_half{}, phidd{}, phid_guess{};
  // A rigid joint's motor torque through the gear in the last substep (the shaft's).
  JointArray rigid_drive{};
  double payload_kg = -1.0;  // the payload link's mass as set in the body

  // Column `joint` of M^-1 at the configuration of the last articulated-body pass.
  void inverseMassColumn(int joint) {
    unit_torque[static_cast<size_t>(6 + joint)] = 1.0;
    body->calcAccelerationDeltasMultiDof(unit_torque.data(), delta.data(), delta_r, delta_v);
    unit_torque[static_cast<size_t>(6 + joint)] = 0.0;
  }
  // The joint accelerations of the last articulated-body pass (Bullet's output layout).
  double abaAcceleration(int joint) const { return scratch_r[body->getNumDofs() + 6 + joint]; }
};

ArmPlant::ArmPlant(PlantModel model)
    : model_(std::move(model)), engine_(std::make_unique<Engine>()) {
  const int n = model_.dof();
  if (n < 1 || n > kMaxJoints) throw PlantModelError(-1, "robot", "plant: unsupported joint count");
  if (model_.joints.size() != model_.robot.dof())
    throw PlantModelError(-1, "joints", "plant: drive trains != joints");
  const double period_s = model_.substep * model_.substeps_per_period;
  if (std::abs(period_s * 1e9 - static_cast<double>(model_.period_ns)) > 1.0) {
    throw PlantModelError(-1, "timing",
                          "plant: period_ns " + std::to_string(model_.period_ns) +
                              " != substep x substeps_per_period (" + fmt(period_s) + " s)");
  }
  buildBody();
  btMultiBody& mb = *engine_->body;
  // BULLET-NOTES: default damping 0.04 and a 100 rad/s velocity clamp would falsify the
  // dynamics; sleeping would make a still arm ignore torques.
  mb.setLinearDamping(0.0);
  mb.setAngularDamping(0.0);
  mb.setMaxCoordinateVelocity(1e6);
  mb.setUseGyroTerm(true);
  mb.setCanSleep(false);
  mb.setHasSelfCollision(false);
  RigidJointStep& rigid = engine_->rigid;
  rigid.joints = n;
  // Verlet's velocity updates are half kicks: the rigid joints' implicit update over h/2.
  const bool verlet = model_.integrator == PlantModel::Integrator::kVerlet;
  rigid.substep = verlet ? 0.5 * model_.substep : model_.substep;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    const double tau = j.current_loop_time_constant;
    current_loop_gain_[k] = tau > 0.0 ? 1.0 - std::exp(-model_.substep / tau) : 1.0;
    if (j.kind != JointDriveTrain::Kind::kRigid) continue;
    const auto c = static_cast<size_t>(rigid.rigid++);
    rigid.index[c] = i;
    rigid.armature[c] = j.reflectedInertia();
    rigid.viscous_h[c] = rigid.substep * j.viscous_friction;
    rigid.coulomb_h[c] = rigid.substep * j.coulomb_friction;
  }
  if (verlet && rigid.rigid > 0 && rigid.rigid < n) {
    throw PlantModelError(-1, "timing.integrator",
                          "verlet steps an arm whose joints are all elastic "
                          "or all rigid; this one mixes them: use euler");
  }
  const int links = n + 1;
  engine_->scratch_r.resize(links + 1);
  engine_->scratch_v.resize(links + 1);
  engine_->scratch_m.resize(links + 1);
  engine_->delta_r.resize(n);
  engine_->delta_v.resize(4 * links + 4);
  setPayload(0.0);
  setUpEndStopsAndCheckStability();
}

ArmPlant::~ArmPlant() = default;

// Base: fixed, its frame is the URDF root link frame (its mass does not matter).
// Links 0..n-1 are the URDF links moved by the joints, in their principal frames; link n
// is the payload, fixed to the flange, with zero mass until one is attached.
void ArmPlant::buildBody() {
  const auto& robot = model_.robot;
  const int n = model_.dof();
  engine_->body = std::make_unique<btMultiBody>(n + 1, 1.0, btVector3(1, 1, 1), true, false);
  btMultiBody& mb = *engine_->body;
  Eigen::Vector3d parent_com = Eigen::Vector3d::Zero();
  const PrincipalAxes base;
  const PrincipalAxes* parent = &base;
  for (int i = 0; i < n; ++i) {
    const auto& j = robot.joints[static_cast<size_t>(i)];
    const auto& l = robot.links[static_cast<size_t>(i)];
    PrincipalAxes& f = engine_->frames[static_cast<size_t>(i)] = principalAxes(l.inertia);
    if (f.moments.minCoeff() < 0.0) {
      throw PlantModelError(-1, "robot",
                            "link " + j.child_link + ": inertia is not positive semi-definite");
    }
    Eigen::Matrix3d parent_to_this = j.origin.linear().transpose();
    if (f.rotated || parent->rotated)
      parent_to_this = f.axes.transpose() * parent_to_this * parent->axes;
    const Eigen::Vector3d to_pivot = j.origin.translation() - parent_com;
    mb.setupRevolute(i, l.mass, bt(f.moments), i - 1, bt(Eigen::Quaterniond(parent_to_this)),
                     bt(inBody(i, j.axis)), bt(i == 0 ? to_pivot : inBody(i - 1, to_pivot)),
                     bt(inBody(i, l.com)), true);
    parent_com = l.com;
    parent = &f;
  }
  engine_->payload_link = n;
  Eigen::Matrix3d flange_rot = robot.flange.linear().transpose();
  if (parent->rotated) flange_rot = flange_rot * parent->axes;
  mb.setupFixed(n, 0.0, btVector3(0, 0, 0), n - 1, bt(Eigen::Quaterniond(flange_rot)),
                bt(inBody(n - 1, robot.flange.translation() - parent_com)),
                bt(model_.payload.com_in_flange), true);
  mb.finalizeMultiDof();
}

Eigen::Vector3d ArmPlant::inBody(int link, const Eigen::Vector3d& v_in_link) const {
  const PrincipalAxes& f = engine_->frames[static_cast<size_t>(link)];
  return f.rotated ? Eigen::Vector3d(f.axes.transpose() * v_in_link) : v_in_link;
}

// 1 / (M^-1)_ii at link angles q without payload: what joint i's link side weighs with
// the other joints free, the lightest it can look.
JointArray ArmPlant::linkSideInertia(const JointArray& q) const {
  PlantState s;
  s.q = q;
  load(s);
  btMultiBody& mb = *engine_->body;
  mb.clearForcesAndTorques();
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(
      0.0, engine_->scratch_r, engine_->scratch_v, engine_->scratch_m, false, false, false);
  JointArray inertia{};
  for (int i = 0; i < dof(); ++i) {
    engine_->inverseMassColumn(i);
    inertia[static_cast<size_t>(i)] = 1.0 / engine_->delta[static_cast<size_t>(6 + i)];
  }
  return inertia;
}

void ArmPlant::setUpEndStopsAndCheckStability() {
  // Home first, so that the engine is left at q = 0 as before.
  const JointArray at_home = linkSideInertia(model_.home);
  const JointArray at_zero = linkSideInertia(JointArray{});
  const double h = model_.substep;
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    const double j_link = std::min(at_home[k], at_zero[k]);
    const bool rigid = j.kind == JointDriveTrain::Kind::kRigid;
    if (!rigid) {
      const double omega_h =
          std::sqrt(j.stiffness * (1.0 / j.reflectedInertia() + 1.0 / j_link)) * h;
      if (omega_h > kMaxOmegaH) {
        refuse(i, "stiffness_nm_per_rad",
               "stiffness " + fmt(j.stiffness) + " N m/rad is too stiff for the substep of " +
                   fmt(h) + " s (rotor-link mode omega h = " + fmt(omega_h) +
                   " > 0.5): use more substeps");
      }
      checkBristles(i, j, h);
      output_friction_band_[k] = outputFrictionBand(i, j, h, j_link);
    }
    if (j.end_stop_stiffness < 0.0 || j.end_stop_damping < 0.0)
      refuse(i,
             j.end_stop_stiffness < 0.0 ? "end_stop_stiffness_nm_per_rad"
                                        : "end_stop_damping_nms_per_rad",
             "end_stop_stiffness and end_stop_damping must be >= 0");
    // The stop moves the link, and the rotor with it where the joint is rigid.
    const double j_stop = j_link + (rigid ? j.reflectedInertia() : 0.0);
    EndStop& e = end_stops_[k];
    e.lower = model_.robot.joints[k].lower;
    e.upper = model_.robot.joints[k].upper;
    e.stiffness = j.end_stop_stiffness > 0.0 ? j.end_stop_stiffness
                                             : j_stop * std::pow(kEndStopOmegaH / h, 2);
    e.damping =
        j.end_stop_damping > 0.0 ? j.end_stop_damping : 2.0 * std::sqrt(e.stiffness * j_stop);
    if (std::sqrt(e.stiffness / j_stop) * h > kMaxOmegaH) {
      refuse(i, "end_stop_stiffness_nm_per_rad",
             "end_stop_stiffness " + fmt(e.stiffness) +
                 " N m/rad is too stiff for the substep of " + fmt(h) + " s");
    }
    if (e.damping * h / j_stop > 1.0) {
      refuse(i, "end_stop_damping_nms_per_rad",
             "end_stop_damping " + fmt(e.damping) + " N m s/rad is too high for the substep of " +
                 fmt(h) + " s");
    }
  }
}

void ArmPlant::setPayload(double mass_kg) const {
  if (mass_kg == engine_->payload_kg) return;
  const auto& p = model_.payload;
  btMultiBody& mb = *engine_->body;
  mb.getLink(engine_->payload_link).m_mass = mass_kg;
  mb.getLink(engine_->payload_link).m_inertiaLocal = cylinderInertia(mass_kg, p.radius, p.length);
  engine_->payload_kg = mass_kg;
}

void ArmPlant::load(const PlantState& s) const {
  setPayload(s.payload_kg);
  btMultiBody& mb = *engine_->body;
  for (int i = 0; i < dof(); ++i) {
    mb.setJointPos(i, s.q[static_cast<size_t>(i)]);
    mb.setJointVel(i, s.qd[static_cast<size_t>(i)]);
  }
}

FlangeTruth ArmPlant::step(const PlantInput& in, PlantState& s) const {
  load(s);
  const bool verlet = model_.integrator == PlantModel::Integrator::kVerlet;
  if (verlet && engine_->rigid.rigid == 0) {
    stepElastic(in, s);
  } else if (verlet) {
    stepRigid(in, s);
  } else {
    for (int sub = 0; sub < model_.substeps_per_period; ++sub) substep(in, s);
  }
  btMultiBody& mb = *engine_->body;
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    s.q[k] = mb.getJointPos(i);
    s.qd[k] = mb.getJointVel(i);
    s.qdd[k] = engine_->qdd[k];
    if (model_.joints[k].kind == JointDriveTrain::Kind::kRigid) {
      s.phi[k] = s.q[k];  // the encoder reads the motor, which is the link here
      s.phid[k] = s.qd[k];
    }
  }
  transmittedTorque(s);
  s.step += 1;
  s.time_ns += model_.period_ns;
  return flangeOfLoaded();
}

void ArmPlant::transmittedTorque(PlantState& s) const {
  const Engine& e = *engine_;
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    if (j.kind != JointDriveTrain::Kind::kRigid)
      s.joint_torque[k] = springTorque(j, s.phi[k], s.phid[k], s.q[k], s.qd[k]);
  }
  // An arm stepped without a rigid pass has no rigid joint.
  for (int c = 0; c < e.rigid.rigid; ++c) {
    const auto k = static_cast<size_t>(e.rigid.index[static_cast<size_t>(c)]);
    s.joint_torque[k] = e.rigid_drive[k] + e.solver.impulse(c) / e.rigid.substep;
  }
}

void ArmPlant::substep(const PlantInput& in, PlantState& s) const {
  btMultiBody& mb = *engine_->body;
  const double h = model_.substep;
  const int n = dof();
  for (int i = 0; i < n; ++i) driveJoint(i, in, s);
  applyExternalForce(in);
  // Fixed substep h (BULLET-NOTES 4: never stepSimulation's default 1/60 s steps).
  const btVector3 g = bt(model_.gravity);
  for (int l = 0; l <= n; ++l) mb.addLinkForce(l, g * mb.getLinkMass(l));
  if (engine_->rigid.rigid == 0) {
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(
        h, engine_->scratch_r, engine_->scratch_v, engine_->scratch_m, false, false, false);
    for (int i = 0; i < n; ++i) engine_->qdd[static_cast<size_t>(i)] = engine_->abaAcceleration(i);
  } else {
    integrateRigid(in);
  }
  mb.stepPositionsMultiDof(h);
  // Forces and torques added above hold for this substep only (BULLET-NOTES 5).
  mb.clearForcesAndTorques();
}

// Verlet's step starts with the motor torques a current loop without lag has at once.
void ArmPlant::unlaggedTorques(const PlantInput& in, PlantState& s) const {
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    if (current_loop_gain_[k] == 1.0) s.motor_torque[k] = in.motor_torque_target[k];
  }
}

// An arm of elastic joints by velocity Verlet (kick, drift, kick): second order in the
// substep where semi-implicit Euler is first order, for one articulated-body pass per
// substep (and one at the period's start). Forces that depend on velocity (spring
// damping, Coriolis, friction, end stops) are evaluated at the Euler-predicted velocity,
// which keeps the order; viscous motor friction is trapezoidal, Coulomb friction an
// impulse per half kick (first order where the motor sticks or slips: a discontinuity).
void ArmPlant::stepElastic(const PlantInput& in, PlantState& s) const {
  Engine& e = *engine_;
  btMultiBody& mb = *e.body;
  const int n = dof();
  const double h = model_.substep, half = 0.5 * h;
  unlaggedTorques(in, s);
  evaluateElastic(in, s, s.phid);
  for (int sub = 0; sub < model_.substeps_per_period; ++sub) {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      e.v_half[k] = mb.getJointVel(i) + half * e.qdd[k];
      mb.setJointVel(i, e.v_half[k]);
      const JointDriveTrain& j = model_.joints[k];
      e.phid_half[k] = motorKick(j, s.phid[k], e.phidd[k], half, false, in.brake[k]);
      s.phi[k] += h * e.phid_half[k];
      if (j.errors.presliding > 0.0)
        s.bristle[k] = bristleDrift(j, s.bristle[k], e.phid_half[k], h);
    }
    mb.stepPositionsMultiDof(h);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      s.motor_torque[k] += (in.motor_torque_target[k] - s.motor_torque[k]) * current_loop_gain_[k];
      mb.setJointVel(i, e.v_half[k] + half * e.qdd[k]);
      e.phid_guess[k] = 2.0 * e.phid_half[k] - s.phid[k];
    }
    evaluateElastic(in, s, e.phid_guess);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      mb.setJointVel(i, e.v_half[k] + half * e.qdd[k]);
      s.phid[k] = motorKick(model_.joints[k], e.phid_half[k], e.phidd[k], half, true, in.brake[k]);
    }
  }
}

// The link accelerations (into qdd) and the motor sides' smooth accelerations (phidd) at
// the engine's link state, the state's motor angles and currents, motor velocities phid.
void ArmPlant::evaluateElastic(const PlantInput& in, const PlantState& s,
                               const JointArray& phid) const {
  Engine& e = *engine_;
  btMultiBody& mb = *e.body;
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    const double q = mb.getJointPos(i), qd = mb.getJointVel(i);
    const double spring = springTorque(j, s.phi[k], phid[k], q, qd);
    double link = spring + outputFriction(j, qd, output_friction_band_[k]);
    if (end_stops_[k].active(q)) link += end_stops_[k].torque(q, qd);
    mb.addJointTorque(i, link);
    const double friction =
        j.errors.presliding > 0.0 ? bristleTorque(j, s.bristle[k], phid[k]) : 0.0;
    e.phidd[k] =
        in.brake[k]
            ? 0.0
            : (j.gear_ratio * shaftTorque(j, s.motor_torque[k], s.phi[k]) - spring - friction) /
                  j.reflectedInertia();
  }
  applyExternalForce(in);
  const btVector3 g = bt(model_.gravity);
  for (int l = 0; l <= n; ++l) mb.addLinkForce(l, g * mb.getLinkMass(l));
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, e.scratch_r, e.scratch_v,
                                                          e.scratch_m, false, false, false);
  for (int i = 0; i < n; ++i) e.qdd[static_cast<size_t>(i)] = e.abaAcceleration(i);
  mb.clearForcesAndTorques();
}

// One joint's torque on the link side for this substep; an elastic joint's motor side
// is stepped here too, on the spring torque at the substep's start.
void ArmPlant::driveJoint(int i, const PlantInput& in, PlantState& s) const {
  btMultiBody& mb = *engine_->body;
  const auto k = static_cast<size_t>(i);
  const JointDriveTrain& j = model_.joints[k];
  // Current loop: first-order lag from the commanded to the actual motor torque.
  s.motor_torque[k] += (in.motor_torque_target[k] - s.motor_torque[k]) * current_loop_gain_[k];
  const double q = mb.getJointPos(i), qd = mb.getJointVel(i);
  const double shaft = shaftTorque(j, s.motor_torque[k], s.phi[k]);
  if (j.kind == JointDriveTrain::Kind::kRigid) {
    engine_->rigid_drive[k] = j.gear_ratio * shaft;
    mb.addJointTorque(i, engine_->rigid_drive[k]);  // friction: integrateRigid
  } else {
    const double spring = springTorque(j, s.phi[k], s.phid[k], q, qd);
    mb.addJointTorque(i, spring + outputFriction(j, qd, output_friction_band_[k]));
    const bool bristles = j.errors.presliding > 0.0 && !in.brake[k];
    const double friction = bristles ? bristleTorque(j, s.bristle[k], s.phid[k]) : 0.0;
    const MotorSideResult m = stepMotorSide(j, s.phi[k], s.phid[k], shaft, spring + friction,
                                            in.brake[k], model_.substep);
    if (bristles) s.bristle[k] = bristleDrift(j, s.bristle[k], m.phid, model_.substep);
    s.phi[k] = m.phi;
    s.phid[k] = m.phid;
  }
  if (end_stops_[k].active(q)) mb.addJointTorque(i, end_stops_[k].torque(q, qd));
}

void ArmPlant::applyExternalForce(const PlantInput& in) const {
  const btVector3 flange_force(in.flange_force[0], in.flange_force[1], in.flange_force[2]);
  if (!(flange_force.length2() > 0.0)) return;
  btMultiBody& mb = *engine_->body;
  // The force acts at its point (the flange by default); Bullet applies link forces at
  // the COM, so the moment of the offset is added as a torque.
  const int link = in.force_link < 0 ? dof() - 1 : in.force_link;
  const Eigen::Vector3d point =
      in.force_link < 0 ? Eigen::Vector3d(model_.robot.flange.translation())
                        : Eigen::Vector3d(in.force_point[0], in.force_point[1], in.force_point[2]);
  const btVector3 at = mb.localPosToWorld(
      link, bt(inBody(link, point - model_.robot.links[static_cast<size_t>(link)].com)));
  const btVector3 com = mb.localPosToWorld(link, btVector3(0, 0, 0));
  mb.addLinkForce(link, flange_force);
  mb.addLinkTorque(link, (at - com).cross(flange_force));
}

// Bullet's articulated-body step without armature, then the rigid joints' correction
// (rigid_joints.h) with the columns of M^-1 at the rigid joints.
void ArmPlant::integrateRigid(const PlantInput& in) const {
  rigidColumns(in);
  JointArray v{};
  for (int i = 0; i < dof(); ++i) v[static_cast<size_t>(i)] = engine_->body->getJointVel(i);
  kickRigid(v);
}

// Bullet's free accelerations a0 (of the forces added to the body) and the columns of
// M^-1 at the rigid joints, at the engine's state: what a rigid joints' velocity update
// solves on.
void ArmPlant::rigidColumns(const PlantInput& in) const {
  btMultiBody& mb = *engine_->body;
  Engine& e = *engine_;
  RigidJointStep& r = e.rigid;
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, e.scratch_r, e.scratch_v,
                                                          e.scratch_m, false, false, false);
  for (int i = 0; i < r.joints; ++i) r.a0[static_cast<size_t>(i)] = e.abaAcceleration(i);
  for (int c = 0; c < r.rigid; ++c) {
    const auto u = static_cast<size_t>(c);
    e.inverseMassColumn(r.index[u]);
    for (int i = 0; i < r.joints; ++i) r.minv_columns(i, c) = e.delta[static_cast<size_t>(6 + i)];
    r.brake[u] = in.brake[static_cast<size_t>(r.index[u])];
  }
}

// The rigid joints' velocity update over rigid.substep from the velocities `from`, on
// the last rigidColumns: into the body, and its accelerations into qdd.
void ArmPlant::kickRigid(const JointArray& from) const {
  Engine& e = *engine_;
  e.rigid.v = from;
  e.solver.solve(e.rigid, e.v_new, e.qdd);
  for (int i = 0; i < e.rigid.joints; ++i) e.body->setJointVel(i, e.v_new[static_cast<size_t>(i)]);
}

// An arm of rigid joints by velocity Verlet (kick, drift, kick), as stepElastic: each
// half kick is the rigid joints' implicit update over h/2 (armature, friction, brakes),
// on the forces at the substep's start or end, the end's evaluated at the Euler-predicted
// velocity and reused for the next start's kick (one articulated-body pass and one set
// of M^-1 columns per substep). Second order but where Coulomb friction sticks or slips.
void ArmPlant::stepRigid(const PlantInput& in, PlantState& s) const {
  Engine& e = *engine_;
  btMultiBody& mb = *e.body;
  const int n = dof();
  const double h = model_.substep, half = 0.5 * h;
  unlaggedTorques(in, s);
  evaluateRigid(in, s);
  for (int sub = 0; sub < model_.substeps_per_period; ++sub) {
    for (int i = 0; i < n; ++i) e.v_half[static_cast<size_t>(i)] = mb.getJointVel(i);
    kickRigid(e.v_half);
    for (int i = 0; i < n; ++i) e.v_half[static_cast<size_t>(i)] = mb.getJointVel(i);
    mb.stepPositionsMultiDof(h);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      s.motor_torque[k] += (in.motor_torque_target[k] - s.motor_torque[k]) * current_loop_gain_[k];
      mb.setJointVel(i, e.v_half[k] + half * e.qdd[k]);
    }
    evaluateRigid(in, s);
    kickRigid(e.v_half);
  }
}

// The forces on a rigid arm at the engine's state (drives through their gears, end
// stops, gravity, the external force) and what the velocity update needs of them.
void ArmPlant::evaluateRigid(const PlantInput& in, const PlantState& s) const {
  Engine& e = *engine_;
  btMultiBody& mb = *e.body;
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    e.rigid_drive[k] = j.gear_ratio * shaftTorque(j, s.motor_torque[k], s.phi[k]);
    double link = e.rigid_drive[k];
    const double q = mb.getJointPos(i);
    if (end_stops_[k].active(q)) link += end_stops_[k].torque(q, mb.getJointVel(i));
    mb.addJointTorque(i, link);
  }
  applyExternalForce(in);
  const btVector3 g = bt(model_.gravity);
  for (int l = 0; l <= n; ++l) mb.addLinkForce(l, g * mb.getLinkMass(l));
  rigidColumns(in);
  mb.clearForcesAndTorques();
}

JointArray ArmPlant::gravityTorque(const PlantState& s) const {
  load(s);
  btMultiBody& mb = *engine_->body;
  const int n = dof();
  // tau_i = - sum over links l >= i of (z_i x (c_l - p_i)) . m_l g: what the joint must
  // supply to hold still. The payload link (index n) counts for every joint.
  JointArray tau{};
  for (int i = 0; i < n; ++i) {
    const auto& j = model_.robot.joints[static_cast<size_t>(i)];
    const auto& l = model_.robot.links[static_cast<size_t>(i)];
    const Eigen::Vector3d z = eig(mb.localDirToWorld(i, bt(inBody(i, j.axis))));
    const Eigen::Vector3d p = eig(mb.localPosToWorld(i, bt(inBody(i, Eigen::Vector3d(-l.com)))));
    double t = 0.0;
    for (int k = i; k <= n; ++k) {
      const double m = mb.getLinkMass(k);
      if (m == 0.0) continue;
      const Eigen::Vector3d c = eig(mb.localPosToWorld(k, btVector3(0, 0, 0)));
      t -= z.dot((c - p).cross(m * model_.gravity));
    }
    tau[static_cast<size_t>(i)] = t;
  }
  return tau;
}

PlantState ArmPlant::equilibrium(const JointArray& q, double payload_kg) const {
  PlantState s;
  s.q = q;
  s.payload_kg = payload_kg;
  const JointArray g = gravityTorque(s);
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    const JointDriveTrain& j = model_.joints[k];
    if (j.kind == JointDriveTrain::Kind::kRigid) {
      s.phi[k] = q[k];
      const double theta_m = j.gear_ratio * q[k];
      s.motor_torque[k] = (g[k] / j.gear_ratio - j.errors.cogging.at(theta_m)) /
                          (1.0 + j.errors.ripple.at(theta_m));
    } else {
      s.phi[k] = phiCarrying(j, q[k], g[k]);
    }
  }
  s.joint_torque = g;
  return s;
}

FlangeTruth ArmPlant::flange(const PlantState& s) const {
  load(s);
  return flangeOfLoaded();
}

Eigen::Vector3d ArmPlant::pointOnLink(const PlantState& s, int link,
                                      const Eigen::Vector3d& point_in_link) const {
  load(s);
  return eig(engine_->body->localPosToWorld(
      link, bt(inBody(link, point_in_link - model_.robot.links[static_cast<size_t>(link)].com))));
}

FlangeTruth ArmPlant::flangeOfLoaded() const {
  btMultiBody& mb = *engine_->body;
  const int last = dof() - 1;
  const auto& robot = model_.robot;
  FlangeTruth f;
  f.position = eig(mb.localPosToWorld(
      last, bt(inBody(last, robot.flange.translation() - robot.links.back().com))));
  Eigen::Matrix3d r;
  for (int c = 0; c < 3; ++c) {
    r.col(c) = eig(mb.localDirToWorld(last, bt(inBody(last, robot.flange.linear().col(c)))));
  }
  f.orientation = Eigen::Quaterniond(r).normalized();
  return f;
}

// From the base outwards in Bullet's link frames (origin at the COM): each pivot is a
// point of the parent, each link turns about its axis relative to the parent.
ArmPlant::PointMotion ArmPlant::pointMotion(const PlantState& s, int link,
                                            const Eigen::Vector3d& point_in_link) const {
  if (link < 0 || link >= dof()) throw std::invalid_argument("pointMotion: no such link");
  load(s);
  const btMultiBody& mb = *engine_->body;
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  // Bullet link frame -> base
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), v = com, a = com, w = com, dw = com;
  for (int i = 0; i <= link; ++i) {
    const btMultibodyLink& l = mb.getLink(i);
    const auto k = static_cast<size_t>(i);
    rot = rot * eig(l.m_cachedRotParentToThis).transpose();
    const Eigen::Vector3d next_com = com + rot * eig(l.m_cachedRVector);
    const Eigen::Vector3d pivot = next_com - rot * eig(l.m_dVector);
    const Eigen::Vector3d axis = rot * eig(l.getAxisTop(0));
    const Eigen::Vector3d to_pivot = pivot - com, to_com = next_com - pivot;
    const Eigen::Vector3d w_next = w + axis * s.qd[k];
    const Eigen::Vector3d dw_next = dw + axis * s.qdd[k] + w.cross(axis * s.qd[k]);
    v += w.cross(to_pivot) + w_next.cross(to_com);
    a += dw.cross(to_pivot) + w.cross(w.cross(to_pivot)) + dw_next.cross(to_com) +
         w_next.cross(w_next.cross(to_com));
    w = w_next;
    dw = dw_next;
    com = next_com;
  }
  const auto k = static_cast<size_t>(link);
  const Eigen::Vector3d r = rot * inBody(link, point_in_link - model_.robot.links[k].com);
  PointMotion m;
  m.position = com + r;
  m.velocity = v + w.cross(r);
  m.acceleration = a + dw.cross(r) + w.cross(w.cross(r));
  const PrincipalAxes& f = engine_->frames[k];
  m.rotation = f.rotated ? Eigen::Matrix3d(rot * f.axes.transpose()) : rot;
  return m;
}

}  // namespace hil::emu
