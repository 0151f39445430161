#pragma once
// What a latched fault word means, in words, whose deadline a watchdog trip says was
// missed, and how it is cleared on the server in question (a bridge has no session reset).
#include <cstdint>
#include <string>

#include "hil_arm/types.h"

namespace hil::sdk {

//! "fault word 2 (drive fault)"
std::string faultWordText(uint32_t word);
//! How a latched fault word is cleared on `server`, and when it may be; for a watchdog
//! trip, whose deadline was missed (the commands, not the feedback).
std::string howToClear(uint32_t word, hil_arm::ServerKind server);
//! Why a fault reset left `word` latched on `server`, and what to do.
std::string whyStillLatched(uint32_t word, hil_arm::ServerKind server);

}  // namespace hil::sdk
