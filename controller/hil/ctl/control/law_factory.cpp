#include "hil/ctl/control/law_factory.h"

#include <algorithm>

#include "hil/ctl/control/abdob_law.h"
#include "hil/ctl/control/cartesian_pd_law.h"
#include "hil/ctl/control/conventional_law.h"
#include "hil/ctl/control/ctc_law.h"
#include "hil/ctl/control/dff_law.h"
#include "hil/ctl/control/dob_dpf_law.h"
#include "hil/ctl/control/fully_closed_law.h"
#include "hil/ctl/control/joint_pd_law.h"
#include "hil/ctl/control/semi_closed_loop_config.h"
#include "hil/ctl/control/tracker_dpf_law.h"

namespace hil::ctl {
namespace {

std::vector<std::string> with(std::vector<std::string> keys, std::vector<std::string> more) {
  keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

const std::vector<LawKind>& laws() {
  static const std::vector<LawKind> kLaws{
      // One line per law.
      {"conventional", kSemiClosedLoopKeys, readConventionalLaw},
      {"dob-dpf", with(kSemiClosedLoopKeys, {"dob"}), readDobDpfLaw},
      {"tracker-dpf", with(kSemiClosedLoopKeys, {"dob", "tracker"}), readTrackerDpfLaw},
      {"fully-closed", with(kSemiClosedLoopKeys, {"tracker"}), readFullyClosedLaw},
      {"joint-pd", {"pd"}, readJointPdLaw},
      {"cartesian-pd", {"cartesian_pd"}, readCartesianPdLaw},
      {"abdob", {"cartesian_pd", "abdob"}, readAbdobLaw},
      {"ctc", {"servo", "ctc"}, readCtcLaw},
      {"dff", {"servo", "dff"}, readDffLaw},
  };
  return kLaws;
}

}  // namespace

std::string lawNames() {
  std::string out;
  for (const LawKind& k : laws()) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

bool someLawReads(const std::string& key) {
  return std::any_of(laws().begin(), laws().end(), [&](const LawKind& k) {
    return std::find(k.keys.begin(), k.keys.end(), key) != k.keys.end();
  });
}

const LawKind& findLaw(const YamlReader& root, const std::string& name) {
  for (const LawKind& k : laws()) {
    if (name == k.name) return k;
  }
  root.fail("law", "unknown law '" + name + "' (known: " + lawNames() + ")");
}

}  // namespace hil::ctl
