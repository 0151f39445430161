#pragma once
// hil-controller's real cycle (the SDK's Robot, law, supervisor, log) on the emulator core
// in one process, through both codecs, holding where the arm starts: for tests that need
// the whole loop on the emulated arm without processes and sockets.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "core_drive_link.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/ctl/trajectory/reference_stream.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/model/rigid_body_model.h"
#include "hil/sdk/robot_impl.h"

namespace hil::test {

class ControllerOnCore {
 public:
  // `controller_config` is a path; the core must have been reset. Holds for `cycles`.
  // `log_csv` non-empty: the log is streamed there, as hil-controller --log does.
  ControllerOnCore(emu::EmulatorCore& core, const std::string& controller_config, size_t cycles,
                   const std::string& log_csv = {}, const ctl::LogLimits& limits = {})
      : cfg_(ctl::loadControllerConfig(controller_config)),
        model_(cfg_.robot, cfg_.gravity),
        kinematics_(cfg_.kinematics(model_)),
        robot_(sdk::connectRobot(makeLink(core), "test", timeout_)),
        hs_(robot_.info()),
        law_(cfg_.law({hs_, model_, *kinematics_, period()})) {
    ctl::waitUntilReady(robot_, *law_);
    const ctl::Measurement m0 = ctl::measurementOf(robot_.read());
    ctl::PathProgram hold;
    hold.segments.push_back({});
    hold.segments.back().duration_s = static_cast<double>(cycles + 50) * period();
    plan_ = ctl::planProgram(hold, *kinematics_, law_->linkAngles(m0), 10, period());
    law_->prepare(plan_);
    law_->reset(m0);
    supervisor_.start(m0);
    stream_ = std::make_unique<ctl::ReferenceStream>(plan_);
    log_ = std::make_unique<ctl::CycleLog>(hs_, 0, law_->signals(), log_csv, limits);
    parts_ = std::make_unique<ctl::CycleParts>(ctl::CycleParts{robot_, *law_, supervisor_, *log_});
  }
  double period() const { return static_cast<double>(hs_.control_period_ns) * 1e-9; }
  void runCycle() {
    if (!stream_->next(ref_)) throw std::logic_error("beyond the hold");
    ctl::runCycle(*parts_, ref_, k_, s_), ++k_;
  }
  const ctl::ControlLaw& law() const { return *law_; }
  const RigidBodyModel& model() const { return model_; }
  ctl::CycleLog& log() { return *log_; }
  const ctl::CycleState& state() const { return s_; }
  const hil_arm::Robot& robot() const { return robot_; }
  //! The periods the core ran.
  uint64_t periods() const { return link_->periods(); }

 private:
  std::unique_ptr<sdk::DriveLink> makeLink(emu::EmulatorCore& core) {
    auto link = std::make_unique<CoreDriveLink>(core);
    link_ = link.get();
    return link;
  }

  const std::chrono::milliseconds timeout_{1000};
  ctl::ControllerConfig cfg_;
  RigidBodyModel model_;
  std::unique_ptr<ctl::InverseKinematics> kinematics_;
  CoreDriveLink* link_ = nullptr;  // owned by robot_
  hil_arm::Robot robot_;
  const HandshakeInfo& hs_;
  std::unique_ptr<ctl::ControlLaw> law_;
  ctl::CycleState s_;
  ctl::Plan plan_;
  std::unique_ptr<ctl::ReferenceStream> stream_;
  ctl::ReferenceSample ref_;
  ctl::Supervisor supervisor_{100.0, 1.0, period()};
  std::unique_ptr<ctl::CycleLog> log_;
  std::unique_ptr<ctl::CycleParts> parts_;
  size_t k_ = 0;
};

}  // namespace hil::test
