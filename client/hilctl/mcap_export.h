#pragma once
// `hilctl record export FILE --mcap OUT`: runs hil-mcap-export (client/web, beside
// hilctl in build/bin), which writes MCAP through @mcap/core with hil-web's channels.
#include <nlohmann/json.hpp>
#include <string>

namespace hil::client {

// The exporter's summary (periods, messages per topic, truncated); throws
// std::runtime_error with its last words when it fails.
nlohmann::json exportMcap(const std::string& recording, const std::string& mcap,
                          const std::string& bin_dir);

}  // namespace hil::client
