#pragma once
// The verbs hilctl has (verbs.cpp lists them).
#include <memory>

#include "hil/v3/session.pb.h"
#include "hilctl/verb.h"

namespace hil::client {

std::unique_ptr<Verb> statusVerb();
std::unique_ptr<Verb> watchVerb();
std::unique_ptr<Verb> resetVerb();
std::unique_ptr<Verb> payloadVerb();
std::unique_ptr<Verb> truthVerb();
std::unique_ptr<Verb> wrenchVerb();
std::unique_ptr<Verb> scenarioVerb();
std::unique_ptr<Verb> faultsVerb();
std::unique_ptr<Verb> recordVerb();
std::unique_ptr<Verb> replayVerb();
std::unique_ptr<Verb> keygenVerb();
std::unique_ptr<Verb> experimentVerb();

}  // namespace hil::client
