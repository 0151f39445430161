#pragma once
// A control law: from what the drive interface measured and the planned reference to a
// joint torque command, once per control period (libfranka's control callback). The
// cycle (run/control_cycle.h) reads, calls the law, supervises and writes; the law never
// touches the drive link. A new law is one file (its class and its config reader) and
// one line in law_factory.cpp.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/model/joint_vector.h"
#include "hil/model/rigid_body_model.h"
#include "hil/wire/frames.h"
#include "hil_arm/robot_state.h"

namespace hil::ctl {

// What the drive interface reported this period (the SDK's state, hil_arm/robot_state.h).
struct Measurement {
  int64_t time_ns;                   // the feedback's emulator time
  const JointVector& q_motor;        // encoder joint angles: counts / CPR * 2 pi / N
  const hil_arm::RobotState& state;  // everything else (sensor samples, status)
};

struct CycleInput {
  const Measurement& measured;
  const ReferenceSample& ref;         // the planned sample for this period
  const JointVector& torque_applied;  // joint torque the drives took last period (N m)
  size_t sample;                      // ref's index in the plan
};

// Figures a law adds to the run's summary.
using LawReport = std::vector<std::pair<std::string, double>>;

// Signals of its own a law puts in the log every cycle (an observer's estimate, where it
// thinks the tool is): named once before the run, their values read after each update.
inline constexpr int kMaxLawSignals = 16;
struct LawSignals {
  std::vector<std::string> names;  // log columns law_NAME_UNIT, at most kMaxLawSignals
  std::vector<std::string> units;  // one per name, as a handshake spells them ("m", "N m")
  std::array<double, kMaxLawSignals> values{};
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // Whether the law can start from this measurement; the cycle waits with the drives
  // disabled until it can (a tracker-fed law needs its first sample).
  virtual bool ready(const Measurement&) { return true; }
  // Where the links are now: the program is planned from there (the encoders see the
  // motors; an elastic arm's links hang below them).
  virtual JointVector linkAngles(const Measurement& m) const { return m.q_motor; }
  // Before the first cycle, the checked plan: for a law that needs figures along the
  // whole path beforehand (the largest inertia), from a ReferenceStream of its own; what
  // it keeps must not grow with the program (the cycle gets each sample as it comes).
  virtual void prepare(const Plan&) {}
  // Filters, integrators and observers from the measured state at the start.
  virtual void reset(const Measurement& m) = 0;
  // The joint torque command (joint side, N m) for this period. Must not allocate.
  virtual const JointVector& update(const CycleInput& in) = 0;
  virtual LawReport report() const { return {}; }
  virtual const LawSignals* signals() const { return nullptr; }
};

// What a law is built against once the drive interface has answered.
struct LawSetup {
  const HandshakeInfo& drive;   // gears, rated torques, period, the sensors and their order
  const RigidBodyModel& model;  // the nominal model from the URDF
  const InverseKinematics& kinematics;
  double period_s;
};

// A law as its config describes it; built when the drive interface is known.
using LawBuilder = std::function<std::unique_ptr<ControlLaw>(const LawSetup&)>;

}  // namespace hil::ctl
