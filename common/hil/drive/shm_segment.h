#pragma once
// What the two ends of a co-located drive connection share: the segment (one ring each
// way), created by the server per connection in a memfd and handed to the client over
// the SEQPACKET socket (SCM_RIGHTS). Only the two processes hold it: nothing is left on
// any file system after either dies. Also the connect packets that open a connection.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "hil/drive/shm_ring.h"

namespace hil::drive {

inline constexpr uint32_t kShmMagic = 0x44494c48;  // "HLID"
//! The shm transport's own version: the connect packet's layout and the segment's. The
//! drive protocol version is checked as on every transport, in the Hello. 3: the segment
//! only for an accepted Hello, a refused one answered without it (kShmRefusedReply).
inline constexpr uint16_t kShmTransportVersion = 3;

struct ShmSegment {
  uint32_t magic;
  uint32_t version;
  ShmRing to_server;
  ShmRing to_client;
};

//! A mapped segment (unmapped and its fd closed on destruction).
class ShmMapping {
 public:
  ShmMapping() = default;
  //! A new zeroed segment in a memfd (throws std::runtime_error saying why not).
  static ShmMapping create();
  //! The segment behind a received fd, checked for size and version (throws).
  static ShmMapping adopt(int fd);
  ShmMapping(ShmMapping&& o) noexcept { *this = std::move(o); }
  ShmMapping& operator=(ShmMapping&& o) noexcept;
  ~ShmMapping() { reset(); }
  void reset();
  ShmSegment* get() const { return segment_; }
  int fd() const { return fd_; }

 private:
  ShmSegment* segment_ = nullptr;
  int fd_ = -1;
};

//! The packets that open a connection (docs/PROTOCOL.md): the server's greeting (this
//! header alone) or its refusal (kShmRefusedText, then the reason) on accept; the client's
//! header and its Hello; the server's answer to that Hello: the segment's fd with the
//! handshake (kShmAccepted), or the drive server's refusal without an fd
//! (kShmRefusedReply, an EmulatorMessage with its Error), after which it closes.
struct ShmConnectHeader {
  uint32_t magic;
  uint16_t version;
  uint16_t refused;  //!< server to client: a ShmVerdict
};
enum ShmVerdict : uint16_t {
  kShmAccepted = 0,      //!< the greeting, or the segment with the handshake
  kShmRefusedText = 1,   //!< the transport refused: the reason's text follows, then it closes
  kShmRefusedReply = 2,  //!< the Hello was refused: the drive Error follows, then it closes
};

//! One packet with an optional fd attached (SCM_RIGHTS); false when the peer is gone.
bool shmSendPacket(int socket, std::span<const uint8_t> a, std::span<const uint8_t> b, int fd);
//! One packet into `out`; its size (0: end of file, -1: nothing or an error, see errno;
//! EMSGSIZE: bigger than `out`, dropped) and the fd that came with it, or -1.
long shmReceivePacket(int socket, std::span<uint8_t> out, int& fd);

}  // namespace hil::drive
