#pragma once
// Ground truth of every control period in a fixed ring, so that evaluation clients can
// page it out while a run goes on. Capacity is set at start-up; nothing allocates later.
#include <array>
#include <cstdint>
#include <vector>

#include "hil/wire/frames.h"

namespace hil::emu {

struct TruthSample {
  uint64_t step = 0;
  int64_t time_ns = 0;
  std::array<double, kMaxJoints> q{};
  std::array<double, kMaxJoints> phi{};
  std::array<double, 3> flange{};
};

class TruthHistory {
 public:
  explicit TruthHistory(size_t capacity) : ring_(capacity) {}
  void clear() { count_ = 0; }
  void push(const TruthSample& s) {
    ring_[static_cast<size_t>(s.step % ring_.size())] = s;
    newest_ = s.step;
    if (count_ < ring_.size()) ++count_;
  }
  bool empty() const { return count_ == 0; }
  uint64_t newest() const { return newest_; }
  uint64_t oldest() const { return count_ == 0 ? 0 : newest_ + 1 - count_; }
  const TruthSample& at(uint64_t step) const {
    return ring_[static_cast<size_t>(step % ring_.size())];
  }

 private:
  std::vector<TruthSample> ring_;
  size_t count_ = 0;
  uint64_t newest_ = 0;
};

}  // namespace hil::emu
