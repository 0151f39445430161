#pragma once
// ZeroMQ CURVE keys on disk and the loopback rule. A key file (hilctl keygen NAME)
// holds two lines, "public: <Z85>" and "secret: <Z85>" (NAME.key, mode 0600); NAME.pub
// holds the public line alone, to hand to the other side. An allow-list is a file of
// public keys, one per line ("public: <Z85>" or the bare key; # comments).
#include <string>
#include <vector>

#include "hil/net/socket_factory.h"

namespace hil::net {

struct CurveKeyPair {
  std::string public_z85;
  std::string secret_z85;
};

CurveKeyPair generateCurveKeyPair();
// Writes NAME.key and NAME.pub; throws if they exist (a key is not overwritten).
void writeCurveKeyFiles(const std::string& base, const CurveKeyPair& keys);
// A key file; `need_secret` false accepts a .pub file. Throws ConfigError naming the file.
CurveKeyPair loadCurveKeyFile(const std::string& path, bool need_secret = true);
std::vector<std::string> loadCurveAllowList(const std::string& path);
// A client's CURVE settings from its key file and the server's public key file; both
// empty: open (loopback); one without the other is an error.
Security curveClient(const std::string& key_path, const std::string& server_key_path);

}  // namespace hil::net
