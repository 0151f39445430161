#pragma once
// `hilctl campaign FILE`: a campaign of lockstep runs on Dask (hil_arm.campaign).
#include <memory>

#include "hilctl/verb.h"

namespace hil::client {

std::unique_ptr<Verb> campaignVerb();

}  // namespace hil::client
