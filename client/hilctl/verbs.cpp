#include "hilctl/campaign_verb.h"
#include "hilctl/session_verbs.h"

namespace hil::client {

// One line per verb.
std::vector<std::unique_ptr<Verb>> allVerbs() {
  std::vector<std::unique_ptr<Verb>> v;
  v.push_back(statusVerb());
  v.push_back(watchVerb());
  v.push_back(resetVerb());
  v.push_back(payloadVerb());
  v.push_back(truthVerb());
  v.push_back(wrenchVerb());
  v.push_back(scenarioVerb());
  v.push_back(faultsVerb());
  v.push_back(recordVerb());
  v.push_back(keygenVerb());
  v.push_back(replayVerb());
  v.push_back(experimentVerb());
  v.push_back(campaignVerb());
  return v;
}

}  // namespace hil::client
