#pragma once
// The client's end of opening a co-located drive connection (shm_endpoint.h,
// shm_segment.h): connect the SEQPACKET socket, read the server's greeting, send the connect
// packet (the header and the first drive message), receive the segment's fd with the reply.
// Shared by every client of shm:// (hil-controller's ShmDriveLink, the tests' raw peer).
#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "hil/drive/shm_endpoint.h"

namespace hil::drive {

//! A socket connected to `parsed`'s name; throws hil_arm::NetworkException (HandshakeTimeout for a
//! timeout) naming `endpoint`.
int shmConnectSocket(const ShmEndpoint& parsed, const std::string& endpoint);
//! The connect packet: the transport's header, then `first` (the Hello). False when the
//! server closed the connection.
bool shmSendConnectPacket(int socket, std::span<const uint8_t> first);
//! One packet from the server into `rx` (its size into `size`): its greeting, or with
//! `segment` its answer to the Hello: the segment's fd (returned) with the handshake after
//! the header, or -1 when the drive server refused the Hello (its Error after the header;
//! the server closes the connection). Throws hil_arm::NetworkException (HandshakeTimeout for a
//! timeout) naming `endpoint` on a timeout, a refusal by the transport (with its reason), an end of
//! file or anything else.
int shmAwaitServerPacket(int socket, std::span<uint8_t> rx, long& size,
                         std::chrono::milliseconds timeout, bool segment,
                         const std::string& endpoint);

}  // namespace hil::drive
