#pragma once
// A fake of comedilib's C API (the link seam: the Comedi back end's tests link this
// instead of libcomedi). It records every call with its arguments, in order, and
// answers from a scripted board: subdevice 1 analog output (16 bits, ±10 V and ±5 V
// ranges), 2 digital I/O, 11 counters (32 bits); the counters' values and the e-stop
// line are set by the test.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hil::bridge::test {

struct FakeComedi {
  std::vector<std::string> calls;         // "comedi_data_write(1,0,range=0,aref=0,32768)"
  std::map<int, uint32_t> counter_value;  // by counter channel
  unsigned estop_bit = 1;                 // the e-stop input's level
  bool calibration_file = false;          // the board has a software calibration file
  bool fail_open = false;
  int fail_data_write_channel = -1;  // this analog channel's writes fail

  // The calls whose name starts with `prefix`, in order.
  std::vector<std::string> only(const std::string& prefix) const;
  void clear() { calls.clear(); }
};

FakeComedi& fakeComedi();  // the one board; reset by resetFakeComedi()
void resetFakeComedi();

}  // namespace hil::bridge::test
