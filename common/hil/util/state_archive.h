#pragma once
// A component's mutable state as bytes, and back. Each stateful component has one
// `visitState(StateArchive&)` that lists its fields once for both directions (the field
// list written once, as MuJoCo's X-macros do). Fixed layout in native byte order: a
// snapshot restores into the same build and the same config it was taken from, which the
// snapshot's own header checks (EmulatorCore::restore).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace hil {

// FNV-1a: a snapshot's checksum, and the fingerprint of what it must be restored into.
inline uint64_t fnv1a(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ull) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

class StateArchive {
 public:
  // Appends every visited field to `out`.
  static StateArchive saving(std::vector<uint8_t>& out) { return StateArchive(&out, {}); }
  // Overwrites every visited field from `in`, in the same order.
  static StateArchive loading(std::span<const uint8_t> in) { return StateArchive(nullptr, in); }
  // Counts the bytes a saving would append with every ring full (offset()): the room a
  // snapshot can need until a variable-length field (the wrench table) changes.
  static StateArchive bounding() {
    StateArchive a(nullptr, {});
    a.bounding_ = true;
    return a;
  }

  bool isLoading() const { return out_ == nullptr && !bounding_; }
  bool isBounding() const { return bounding_; }
  // Loading: false once a field asked for more bytes than were left (it is then untouched).
  bool ok() const { return ok_; }
  size_t offset() const { return at_; }  // loading, bounding
  bool atEnd() const { return at_ == in_.size(); }
  size_t remaining() const { return in_.size() - at_; }
  // Loading: a field's value cannot be right (a count larger than the bytes left).
  void fail() { ok_ = false; }

  template <class T>
  requires std::is_trivially_copyable_v<T>
  void operator()(T& value) { bytes(&value, sizeof(T)); }
  // An Eigen vector or matrix of fixed size (Eigen's types are not trivially copyable).
  template <class Derived>
  void eigen(Eigen::PlainObjectBase<Derived>& m) {
    bytes(m.data(), sizeof(typename Derived::Scalar) * static_cast<size_t>(m.size()));
  }
  // The live entries of a ring buffer, `count` from `head` (visit both first): the others
  // are never read before they are written again, so a snapshot leaves them out.
  template <class T, size_t N>
  void ring(std::array<T, N>& r, uint64_t head, uint64_t count) {
    if (bounding_) count = N;
    for (uint64_t i = 0; i < count && i < N; ++i) (*this)(r[(head + i) % N]);
  }
  // Loading: passes over `size` bytes of a field an older format had; else nothing.
  void skip(size_t size) {
    if (!isLoading()) return;
    if (!ok_ || in_.size() - at_ < size) {
      ok_ = false;
      return;
    }
    at_ += size;
  }
  void bytes(void* data, size_t size) {
    if (size == 0) return;  // an empty container's data() may be null: nothing to copy
    if (bounding_) {
      at_ += size;
      return;
    }
    if (out_ != nullptr) {
      const auto* p = static_cast<const uint8_t*>(data);
      out_->insert(out_->end(), p, p + size);
      return;
    }
    if (!ok_ || in_.size() - at_ < size) {
      ok_ = false;
      return;
    }
    std::memcpy(data, in_.data() + at_, size);
    at_ += size;
  }

 private:
  StateArchive(std::vector<uint8_t>* out, std::span<const uint8_t> in) : out_(out), in_(in) {}
  std::vector<uint8_t>* out_;
  std::span<const uint8_t> in_;
  size_t at_ = 0;
  bool ok_ = true;
  bool bounding_ = false;
};

}  // namespace hil
