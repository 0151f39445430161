#pragma once
// The DOB-DPF arm's kinematics as its controller config builds them (the paper's closed
// form on the config's DH table), for the unit tests.
#include <memory>
#include <string>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/paper_ik.h"

namespace hil::test {

struct DobDpfKinematics {
  ctl::ControllerConfig cfg = ctl::loadControllerConfig(
      std::string(HIL_SOURCE_DIR) + "/configs/controller/dobdpf_conventional.yaml");
  RigidBodyModel model{cfg.robot};
  std::unique_ptr<ctl::InverseKinematics> owned = cfg.kinematics(model);
  const ctl::PaperIk& ik = dynamic_cast<const ctl::PaperIk&>(*owned);
};

}  // namespace hil::test
