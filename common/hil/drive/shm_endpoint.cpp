#include "hil/drive/shm_endpoint.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <stdexcept>

namespace hil::drive {
namespace {

constexpr char kScheme[] = "shm://";

uint64_t number(const std::string& endpoint, const std::string& key, const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 9) {
    throw std::runtime_error("endpoint " + endpoint + ": " + key + " wants a whole number, not '" +
                             text + "'");
  }
  return std::stoull(text);
}

void option(ShmEndpoint& e, const std::string& endpoint, const std::string& item) {
  const auto eq = item.find('=');
  const std::string key = item.substr(0, eq);
  const std::string value = eq == std::string::npos ? std::string() : item.substr(eq + 1);
  if (key == "spin_us") {
    e.spin_ns = static_cast<int64_t>(number(endpoint, key, value)) * 1000;
  } else if (key == "allow_uid") {
    for (size_t at = 0; at <= value.size();) {
      const size_t comma = std::min(value.find(',', at), value.size());
      e.allow_uids.push_back(
          static_cast<uid_t>(number(endpoint, key, value.substr(at, comma - at))));
      at = comma + 1;
    }
  } else {
    throw std::runtime_error("endpoint " + endpoint + ": unknown option '" + key +
                             "' (known: spin_us, allow_uid)");
  }
}

}  // namespace

bool isShmEndpoint(const std::string& endpoint) {
  return endpoint.rfind(kScheme, 0) == 0;
}

ShmEndpoint parseShmEndpoint(const std::string& endpoint) {
  if (!isShmEndpoint(endpoint)) {
    throw std::runtime_error("endpoint " + endpoint + " is not shm://NAME");
  }
  const std::string rest = endpoint.substr(sizeof kScheme - 1);
  const auto query = rest.find('?');
  ShmEndpoint e;
  e.name = rest.substr(0, query);
  if (e.name.empty() || e.name.size() > 90 ||
      e.name.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.") !=
          std::string::npos) {
    throw std::runtime_error("endpoint " + endpoint +
                             ": NAME must be 1-90 letters, digits, '-', '_' or '.'");
  }
  for (size_t at = query; at != std::string::npos && at + 1 <= rest.size();) {
    const size_t amp = rest.find('&', at + 1);
    option(e, endpoint, rest.substr(at + 1, amp == std::string::npos ? amp : amp - at - 1));
    at = amp;
  }
  return e;
}

sockaddr_un shmSocketAddress(const std::string& name, socklen_t& length) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string abstract = "hil-drive/" + name;  // sun_path[0] stays 0: abstract
  std::memcpy(addr.sun_path + 1, abstract.data(), abstract.size());
  length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + abstract.size());
  return addr;
}

std::string shmPeerRefusal(uid_t peer_uid, uid_t own_uid, const std::vector<uid_t>& allow_uids) {
  if (peer_uid == own_uid) return {};
  for (const uid_t u : allow_uids) {
    if (u == peer_uid) return {};
  }
  return "user " + std::to_string(peer_uid) + " may not lease these drives (the server runs as " +
         std::to_string(own_uid) +
         "; admit other users with shm://NAME?allow_uid=" + std::to_string(peer_uid) + ")";
}

}  // namespace hil::drive
