#pragma once
// The Comedi back end: the bridge's I/O on a Comedi-supported DAQ board (NI, Measurement
// Computing, Advantech, ...), through comedilib's C API. Per joint an analog output
// channel (the range that covers ±range_v, Comedi's software calibration when the board
// has a calibration file, its hardware calibration otherwise), a counter channel in
// quadrature X4 with hardware up/down counting (and index reset if asked), widened from
// the counter's 32 bits to int64 across wraps, counted from the joint's zero (zero_counts,
// or the pose at start without it) in the joint's sense; digital lines for enable and brake
// (configured as outputs) and the e-stop (an input), each with its active level.
// Opening, configuring and the calibration lookup throw std::runtime_error naming the
// device, subdevice and channel; the cyclic calls return a status.
#include <comedilib.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/io_backend.h"

namespace hil::bridge {

class ComediBackend : public IoBackend {
 public:
  explicit ComediBackend(const BridgeConfig& config);
  ~ComediBackend() override;
  ComediBackend(const ComediBackend&) = delete;
  ComediBackend& operator=(const ComediBackend&) = delete;

  std::string describe() const override { return description_; }
  int jointCount() const override { return static_cast<int>(joints_.size()); }
  bool readInputs(IoInputs& in) override;
  bool writeVoltage(int joint, double volts) override;
  bool writeEnable(int joint, bool on) override;
  bool writeBrake(int joint, bool engaged) override;
  const char* lastError() const override { return error_.data(); }

 private:
  struct Joint {
    BridgeJoint config;
    unsigned range = 0;             // the analog output's range index
    lsampl_t maxdata = 0;           // the DAC's largest code
    comedi_polynomial_t to_code{};  // volts to the DAC code, calibrated
    lsampl_t counter_mask = 0;      // the counter's width
    lsampl_t last_raw = 0;          // the counter's last value
    int64_t counter = 0;            // widened from the first reading, read as signed
    int64_t zero = 0;               // what `counter` reads at the joint's zero
  };
  void openDevice(const BridgeConfig& config);
  void setUpAnalogOut(Joint& j);
  void setUpCounter(Joint& j);
  void setUpLine(const DigitalLine& line, bool output, const std::string& what);
  bool writeLine(const DigitalLine& line, bool active);
  bool fail(const char* what, int subdevice, int channel);
  [[noreturn]] void setupFailed(const std::string& what, const ComediChannel& at) const;

  comedi_t* device_ = nullptr;
  comedi_calibration_t* calibration_ = nullptr;  // when the board has a calibration file
  std::string device_path_;
  std::string description_;
  std::vector<Joint> joints_;
  DigitalLine estop_;
  std::array<char, 160> error_{};
};

}  // namespace hil::bridge
