#pragma once
// What a latched fault word means, in words, and how it is cleared.
#include <cstdint>
#include <string>

namespace hil::sdk {

//! "fault word 2 (drive fault)"
std::string faultWordText(uint32_t word);
//! How a latched fault word is cleared, and when it may be.
std::string howToClear(uint32_t word);
//! Why a fault reset left `word` latched, and what to do.
std::string whyStillLatched(uint32_t word);

}  // namespace hil::sdk
