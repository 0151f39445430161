#include "hil/drive/shm_segment.h"

#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hil::drive {

ShmMapping& ShmMapping::operator=(ShmMapping&& o) noexcept {
  if (this != &o) {
    reset();
    segment_ = o.segment_;
    fd_ = o.fd_;
    o.segment_ = nullptr;
    o.fd_ = -1;
  }
  return *this;
}

void ShmMapping::reset() {
  if (segment_ != nullptr) ::munmap(segment_, sizeof(ShmSegment));
  if (fd_ >= 0) ::close(fd_);
  segment_ = nullptr;
  fd_ = -1;
}

ShmMapping ShmMapping::create() {
  ShmMapping m;
  m.fd_ = ::memfd_create("hil-drive", MFD_CLOEXEC);
  if (m.fd_ < 0 || ::ftruncate(m.fd_, sizeof(ShmSegment)) != 0) {
    throw std::runtime_error(std::string("shm drive segment: ") + std::strerror(errno));
  }
  void* p = ::mmap(nullptr, sizeof(ShmSegment), PROT_READ | PROT_WRITE, MAP_SHARED, m.fd_, 0);
  if (p == MAP_FAILED) {
    throw std::runtime_error(std::string("shm drive segment mmap: ") + std::strerror(errno));
  }
  m.segment_ = static_cast<ShmSegment*>(p);  // zero-filled: both rings empty
  m.segment_->magic = kShmMagic;
  m.segment_->version = kShmTransportVersion;
  return m;
}

ShmMapping ShmMapping::adopt(int fd) {
  ShmMapping m;
  m.fd_ = fd;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<size_t>(st.st_size) != sizeof(ShmSegment)) {
    throw std::runtime_error(
        "shm drive segment from the server has the wrong size (another "
        "build of hil-arm?)");
  }
  void* p = ::mmap(nullptr, sizeof(ShmSegment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) {
    throw std::runtime_error(std::string("shm drive segment mmap: ") + std::strerror(errno));
  }
  m.segment_ = static_cast<ShmSegment*>(p);
  if (m.segment_->magic != kShmMagic || m.segment_->version != kShmTransportVersion) {
    throw std::runtime_error("shm drive segment of another transport version");
  }
  return m;
}

bool shmSendPacket(int socket, std::span<const uint8_t> a, std::span<const uint8_t> b, int fd) {
  iovec iov[2] = {{const_cast<uint8_t*>(a.data()), a.size()},
                  {const_cast<uint8_t*>(b.data()), b.size()}};
  msghdr msg{};
  msg.msg_iov = iov;
  msg.msg_iovlen = 2;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  if (fd >= 0) {
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    cmsghdr* c = CMSG_FIRSTHDR(&msg);
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_RIGHTS;
    c->cmsg_len = CMSG_LEN(sizeof(int));
    std::memcpy(CMSG_DATA(c), &fd, sizeof(int));
  }
  return ::sendmsg(socket, &msg, MSG_NOSIGNAL | MSG_DONTWAIT) >= 0;
}

long shmReceivePacket(int socket, std::span<uint8_t> out, int& fd) {
  fd = -1;
  iovec iov{out.data(), out.size()};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(socket, &msg, MSG_DONTWAIT | MSG_CMSG_CLOEXEC);
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); n >= 0 && c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS) {
      std::memcpy(&fd, CMSG_DATA(c), sizeof(int));
    }
  }
  if (n >= 0 && (msg.msg_flags & MSG_TRUNC) != 0) {
    errno = EMSGSIZE;  // bigger than `out`: never handed on cut short
    return -1;
  }
  return static_cast<long>(n);
}

}  // namespace hil::drive
