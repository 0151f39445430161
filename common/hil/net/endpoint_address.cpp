#include "hil/net/endpoint_address.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>

#include <memory>

namespace hil::net {
namespace {

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

std::string numeric(const sockaddr* a) {
  char buf[INET6_ADDRSTRLEN] = "";
  if (a->sa_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a)->sin_addr, buf, sizeof buf);
  } else if (a->sa_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr, buf, sizeof buf);
  }
  return buf;
}

// getaddrinfo with `flags`: every address of `name` as numeric text.
std::vector<std::string> lookUp(const std::string& name, int flags) {
  ::addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = flags;
  ::addrinfo* found = nullptr;
  if (getaddrinfo(name.c_str(), nullptr, &hints, &found) != 0) return {};
  std::unique_ptr<::addrinfo, decltype(&freeaddrinfo)> hold(found, freeaddrinfo);
  std::vector<std::string> out;
  for (const ::addrinfo* a = found; a != nullptr; a = a->ai_next)
    out.push_back(numeric(a->ai_addr));
  return out;
}

bool loopbackAddress(const std::string& text) {
  in_addr v4{};
  if (inet_pton(AF_INET, text.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, text.c_str(), &v6) != 1) return false;
  if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
  // ::ffff:127.x.y.z, an IPv4 loopback address in IPv6 form.
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

// The address part of tcp://[SOURCE;]ADDRESS:PORT or ws://ADDRESS:PORT/PATH, without
// brackets; empty if there is none.
std::string hostOf(std::string rest, bool ws) {
  if (ws) rest = rest.substr(0, rest.find('/'));
  const auto source_end = rest.rfind(';');
  if (source_end != std::string::npos) rest = rest.substr(source_end + 1);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon + 1 == rest.size()) return {};
  std::string host = rest.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  return host;
}

}  // namespace

std::vector<std::string> resolveOnThisMachine(const std::string& name) {
  std::vector<std::string> out = lookUp(name, AI_NUMERICHOST);
  if (!out.empty()) return out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
      if (i->ifa_addr != nullptr && name == i->ifa_name &&
          (i->ifa_addr->sa_family == AF_INET || i->ifa_addr->sa_family == AF_INET6)) {
        out.push_back(numeric(i->ifa_addr));
      }
    }
    freeifaddrs(list);
  }
  if (!out.empty()) return out;
  return lookUp(name, 0);
}

std::string endpointFormProblem(const std::string& endpoint, const std::string& what,
                                bool shm_allowed) {
  const std::string forms =
      std::string("give ipc://PATH, tcp://HOST:PORT") + (shm_allowed ? " or shm://NAME" : "");
  const std::string named =
      (what.empty() ? "endpoint '" : "the " + what + " endpoint '") + endpoint + "'";
  const size_t scheme_end = endpoint.find("://");
  if (scheme_end == std::string::npos) return named + " has no transport: " + forms;
  const std::string scheme = endpoint.substr(0, scheme_end);
  const std::string address = endpoint.substr(scheme_end + 3);
  const bool known =
      scheme == "tcp" || scheme == "ipc" || scheme == "inproc" || (shm_allowed && scheme == "shm");
  if (!known) return named + ": transport " + scheme + ":// is not one of ours: " + forms;
  if (address.empty()) return named + " names no address after " + scheme + "://";
  if (scheme != "tcp") return {};
  const size_t colon = address.rfind(':');
  const std::string port = colon == std::string::npos ? "" : address.substr(colon + 1);
  const bool numeric = !port.empty() && port.find_first_not_of("0123456789") == std::string::npos;
  if (colon == 0 || (!numeric && port != "*"))
    return named + ": tcp:// needs HOST:PORT (a port number, or * for any on a bind)";
  return {};
}

EndpointReach classifyEndpoint(const std::string& endpoint, const AddressResolver& resolve) {
  if (startsWith(endpoint, "ipc://") || startsWith(endpoint, "inproc://") ||
      startsWith(endpoint, "shm://")) {
    return {true, "this machine only (" + endpoint.substr(0, endpoint.find(':')) + ")"};
  }
  const bool tcp = startsWith(endpoint, "tcp://");
  const bool ws = startsWith(endpoint, "ws://");
  if (!tcp && !ws) return {false, "a transport that is not known to stay on this machine"};
  const std::string host = hostOf(endpoint.substr(tcp ? 6 : 5), ws);
  if (host.empty()) return {false, "an address that does not parse"};
  if (host == "*") return {false, "every interface (* is 0.0.0.0)"};
  const std::vector<std::string> addresses = resolve(host);
  if (addresses.empty()) return {false, "'" + host + "', which names no address here"};
  std::string list;
  bool all_loopback = true;
  for (const std::string& a : addresses) {
    all_loopback = all_loopback && loopbackAddress(a);
    list += (list.empty() ? "" : ", ") + a;
  }
  return {all_loopback, host == list ? host : host + " (" + list + ")"};
}

}  // namespace hil::net
