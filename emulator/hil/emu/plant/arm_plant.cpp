#include "hil/emu/plant/arm_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <stdexcept>

#include "hil/emu/plant/motor_side.h"

namespace hil::emu {
namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btQuaternion bt(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

// A solid cylinder about its z axis.
btVector3 cylinderInertia(double m, double r, double len) {
  const double side = m * (3.0 * r * r + len * len) / 12.0;
  return {side, side, 0.5 * m * r * r};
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
  int payload_link = 0;
};

ArmPlant::ArmPlant(PlantModel model)
    : model_(std::move(model)), engine_(std::make_unique<Engine>()) {
  const auto& robot = model_.robot;
  const int n = model_.dof();
  if (n < 1 || n > kMaxJoints) throw std::invalid_argument("plant: unsupported joint count");
  if (model_.joints.size() != robot.dof())
    throw std::invalid_argument("plant: drive trains != joints");

  // Base: fixed, its frame is the URDF root link frame (its mass does not matter).
  // Links 0..n-1 are the URDF links moved by the joints; link n is the payload, fixed to
  // the flange, with zero mass until one is attached.
  engine_->body = std::make_unique<btMultiBody>(n + 1, 1.0, btVector3(1, 1, 1), true, false);
  btMultiBody& mb = *engine_->body;
  Eigen::Vector3d parent_com = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const auto& j = robot.joints[static_cast<size_t>(i)];
    const auto& l = robot.links[static_cast<size_t>(i)];
    const Eigen::Quaterniond parent_to_this(j.origin.linear().transpose());
    mb.setupRevolute(i, l.mass, bt(Eigen::Vector3d(l.inertia.diagonal())), i - 1,
                     bt(parent_to_this), bt(j.axis),
                     bt(Eigen::Vector3d(j.origin.translation() - parent_com)), bt(l.com), true);
    parent_com = l.com;
  }
  engine_->payload_link = n;
  const Eigen::Quaterniond flange_rot(robot.flange.linear().transpose());
  mb.setupFixed(n, 0.0, btVector3(0, 0, 0), n - 1, bt(flange_rot),
                bt(Eigen::Vector3d(robot.flange.translation() - parent_com)),
                bt(model_.payload.com_in_flange), true);
  mb.finalizeMultiDof();
  // BULLET-NOTES: default damping 0.04 and a 100 rad/s velocity clamp would falsify the
  // dynamics; sleeping would make a still arm ignore torques.
  mb.setLinearDamping(0.0);
  mb.setAngularDamping(0.0);
  mb.setMaxCoordinateVelocity(1e6);
  mb.setUseGyroTerm(true);
  mb.setCanSleep(false);
  mb.setHasSelfCollision(false);
  for (int i = 0; i < n; ++i) {
    const double tau = model_.joints[static_cast<size_t>(i)].current_loop_time_constant;
    current_loop_gain_[static_cast<size_t>(i)] =
        tau > 0.0 ? 1.0 - std::exp(-model_.substep / tau) : 1.0;
  }
  const int links = n + 1;
  engine_->scratch_r.resize(links + 1);
  engine_->scratch_v.resize(links + 1);
  engine_->scratch_m.resize(links + 1);
  setPayload(0.0);
}

ArmPlant::~ArmPlant() = default;

void ArmPlant::setPayload(double mass_kg) {
  if (mass_kg == payload_in_engine_) return;
  const auto& p = model_.payload;
  btMultiBody& mb = *engine_->body;
  mb.getLink(engine_->payload_link).m_mass = mass_kg;
  mb.getLink(engine_->payload_link).m_inertiaLocal = cylinderInertia(mass_kg, p.radius, p.length);
  payload_in_engine_ = mass_kg;
}

void ArmPlant::load(const PlantState& s) {
  setPayload(s.payload_kg);
  btMultiBody& mb = *engine_->body;
  for (int i = 0; i < dof(); ++i) {
    mb.setJointPos(i, s.q[static_cast<size_t>(i)]);
    mb.setJointVel(i, s.qd[static_cast<size_t>(i)]);
  }
}

FlangeTruth ArmPlant::step(const PlantInput& in, PlantState& s) {
  load(s);
  btMultiBody& mb = *engine_->body;
  const double h = model_.substep;
  const int n = dof();
  const btVector3 flange_force(in.flange_force[0], in.flange_force[1], in.flange_force[2]);
  const bool has_force = flange_force.length2() > 0.0;
  for (int sub = 0; sub < model_.substeps_per_period; ++sub) {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      const JointDriveTrain& j = model_.joints[k];
      // Current loop: first-order lag from the commanded to the actual motor torque.
      s.motor_torque[k] += (in.motor_torque_target[k] - s.motor_torque[k]) * current_loop_gain_[k];
      const double q = mb.getJointPos(i), qd = mb.getJointVel(i);
      const double spring = j.stiffness * (s.phi[k] - q) + j.spring_damping * (s.phid[k] - qd);
      mb.addJointTorque(i, spring);
      const MotorSideResult m =
          stepMotorSide(j, s.phi[k], s.phid[k], s.motor_torque[k], spring, in.brake[k], h);
      s.phi[k] = m.phi;
      s.phid[k] = m.phid;
    }
    if (has_force) {
      // The force acts at its point (the flange by default); Bullet applies link forces
      // at the COM, so the moment of the offset is added as a torque.
      const int link = in.force_link < 0 ? n - 1 : in.force_link;
      const Eigen::Vector3d point =
          in.force_link < 0
              ? Eigen::Vector3d(model_.robot.flange.translation())
              : Eigen::Vector3d(in.force_point[0], in.force_point[1], in.force_point[2]);
      const btVector3 at = mb.localPosToWorld(
          link, bt(Eigen::Vector3d(point - model_.robot.links[static_cast<size_t>(link)].com)));
      const btVector3 com = mb.localPosToWorld(link, btVector3(0, 0, 0));
      mb.addLinkForce(link, flange_force);
      mb.addLinkTorque(link, (at - com).cross(flange_force));
    }
    // Fixed substep h (BULLET-NOTES 4: never stepSimulation's default 1/60 s steps).
    const btVector3 g = bt(model_.gravity);
    for (int l = 0; l <= n; ++l) mb.addLinkForce(l, g * mb.getLinkMass(l));
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(
        h, engine_->scratch_r, engine_->scratch_v, engine_->scratch_m, false, false, false);
    mb.stepPositionsMultiDof(h);
    // Forces and torques added above hold for this substep only (BULLET-NOTES 5).
    mb.clearForcesAndTorques();
  }
  for (int i = 0; i < n; ++i) {
    s.q[static_cast<size_t>(i)] = mb.getJointPos(i);
    s.qd[static_cast<size_t>(i)] = mb.getJointVel(i);
  }
  s.step += 1;
  s.time_ns += static_cast<int64_t>(std::llround(h * 1e9)) * model_.substeps_per_period;
  return flangeOfLoaded();
}

JointArray ArmPlant::gravityTorque(const PlantState& s) {
  load(s);
  btMultiBody& mb = *engine_->body;
  const int n = dof();
  // tau_i = - sum over links l >= i of (z_i x (c_l - p_i)) . m_l g: what the joint must
  // supply to hold still. The payload link (index n) counts for every joint.
  JointArray tau{};
  for (int i = 0; i < n; ++i) {
    const auto& j = model_.robot.joints[static_cast<size_t>(i)];
    const auto& l = model_.robot.links[static_cast<size_t>(i)];
    const Eigen::Vector3d z = eig(mb.localDirToWorld(i, bt(j.axis)));
    const Eigen::Vector3d p = eig(mb.localPosToWorld(i, bt(Eigen::Vector3d(-l.com))));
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

PlantState ArmPlant::equilibrium(const JointArray& q, double payload_kg) {
  PlantState s;
  s.q = q;
  s.payload_kg = payload_kg;
  const JointArray g = gravityTorque(s);
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    s.phi[k] = q[k] + g[k] / model_.joints[k].stiffness;
  }
  return s;
}

FlangeTruth ArmPlant::flange(const PlantState& s) {
  load(s);
  return flangeOfLoaded();
}

Eigen::Vector3d ArmPlant::pointOnLink(int link, const Eigen::Vector3d& point_in_link) const {
  return eig(engine_->body->localPosToWorld(
      link,
      bt(Eigen::Vector3d(point_in_link - model_.robot.links[static_cast<size_t>(link)].com))));
}

FlangeTruth ArmPlant::flangeOfLoaded() {
  btMultiBody& mb = *engine_->body;
  const int last = dof() - 1;
  const auto& robot = model_.robot;
  FlangeTruth f;
  f.position = eig(mb.localPosToWorld(
      last, bt(Eigen::Vector3d(robot.flange.translation() - robot.links.back().com))));
  Eigen::Matrix3d r;
  for (int c = 0; c < 3; ++c) {
    r.col(c) = eig(mb.localDirToWorld(last, bt(Eigen::Vector3d(robot.flange.linear().col(c)))));
  }
  f.orientation = Eigen::Quaterniond(r).normalized();
  return f;
}

}  // namespace hil::emu
