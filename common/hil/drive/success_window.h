#pragma once
// What share of the last 100 periods had a fresh command (status' command_success_rate),
// for hil-emulator and hil-bridge alike. Fixed size: pushed from the cycle.
#include <array>

namespace hil::drive {

// The commands whose fate was decided over the last 100 periods.
class SuccessWindow {
 public:
  static constexpr int kPeriods = 100;
  void push(bool ok) {
    if (count_ == kPeriods) ok_count_ -= bits_[static_cast<size_t>(head_)] ? 1 : 0;
    bits_[static_cast<size_t>(head_)] = ok;
    ok_count_ += ok ? 1 : 0;
    head_ = (head_ + 1) % kPeriods;
    count_ = count_ < kPeriods ? count_ + 1 : count_;
  }
  void clear() { *this = SuccessWindow{}; }
  // The share of periods with a fresh command (1 before any period has run).
  double rate() const { return count_ == 0 ? 1.0 : static_cast<double>(ok_count_) / count_; }

 private:
  std::array<bool, kPeriods> bits_{};
  int head_ = 0, count_ = 0, ok_count_ = 0;
};

}  // namespace hil::drive
