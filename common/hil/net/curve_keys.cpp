#include "hil/net/curve_keys.h"

#include <sys/stat.h>
#include <zmq.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "hil/util/config_error.h"

namespace hil::net {
namespace {

constexpr size_t kZ85Length = 40;

bool isZ85Key(const std::string& s) {
  if (s.size() != kZ85Length) return false;
  uint8_t raw[32];
  return zmq_z85_decode(raw, s.c_str()) != nullptr;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace

CurveKeyPair generateCurveKeyPair() {
  char pub[kZ85Length + 1], sec[kZ85Length + 1];
  if (zmq_curve_keypair(pub, sec) != 0) {
    throw std::runtime_error("this libzmq has no CURVE support (built without libsodium)");
  }
  return {pub, sec};
}

void writeCurveKeyFiles(const std::string& base, const CurveKeyPair& k) {
  const std::string key = base + ".key", pub = base + ".pub";
  for (const auto& p : {key, pub}) {
    if (std::filesystem::exists(p)) throw std::runtime_error(p + " exists; not overwritten");
  }
  {
    std::ofstream out(key);
    out << "# hil-arm CURVE key pair: keep this file secret\npublic: " << k.public_z85
        << "\nsecret: " << k.secret_z85 << "\n";
    if (!out) throw std::runtime_error("cannot write " + key);
  }
  ::chmod(key.c_str(), 0600);
  std::ofstream out(pub);
  out << "public: " << k.public_z85 << "\n";
  if (!out) throw std::runtime_error("cannot write " + pub);
}

CurveKeyPair loadCurveKeyFile(const std::string& path, bool need_secret) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot read the key file");
  CurveKeyPair k;
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.rfind("public:", 0) == 0) k.public_z85 = trim(line.substr(7));
    if (line.rfind("secret:", 0) == 0) k.secret_z85 = trim(line.substr(7));
  }
  if (!isZ85Key(k.public_z85)) throw ConfigError(path, "public", "no valid 40-character Z85 key");
  if (need_secret && !isZ85Key(k.secret_z85)) {
    throw ConfigError(path, "secret", "no valid 40-character Z85 key (a .pub file has none)");
  }
  return k;
}

std::vector<std::string> loadCurveAllowList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot read the allow-list");
  std::vector<std::string> keys;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("public:", 0) == 0) line = trim(line.substr(7));
    if (!isZ85Key(line)) {
      throw ConfigError(path, "line " + std::to_string(n), "not a 40-character Z85 public key");
    }
    keys.push_back(line);
  }
  if (keys.empty()) throw ConfigError(path, "", "the allow-list holds no keys");
  return keys;
}

Security curveClient(const std::string& key_path, const std::string& server_key_path) {
  if (key_path.empty() && server_key_path.empty()) return {};
  if (key_path.empty() || server_key_path.empty()) {
    throw std::runtime_error(
        "CURVE needs both --curve-key (yours) and --server-key (the daemon's)");
  }
  const CurveKeyPair own = loadCurveKeyFile(key_path);
  const CurveKeyPair server = loadCurveKeyFile(server_key_path, false);
  Security s;
  s.client = CurveClient{server.public_z85, own.public_z85, own.secret_z85};
  return s;
}
}  // namespace hil::net
