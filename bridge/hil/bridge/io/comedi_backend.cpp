#include "hil/bridge/io/comedi_backend.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hil::bridge {
namespace {

std::string comediError() {
  return comedi_strerror(comedi_errno());
}

}  // namespace

ComediBackend::ComediBackend(const BridgeConfig& config)
    : device_path_(config.device), estop_(config.estop) {
  openDevice(config);
  try {
    for (const BridgeJoint& c : config.joints) {
      Joint j;
      j.config = c;
      setUpAnalogOut(j);
      setUpCounter(j);
      setUpLine(c.enable, true, "enable of " + c.name);
      setUpLine(c.brake_release, true, "brake_release of " + c.name);
      joints_.push_back(j);
    }
    setUpLine(estop_, false, "estop");
  } catch (...) {
    writeSafeState(*this);  // whatever was set up so far
    if (calibration_ != nullptr) comedi_cleanup_calibration(calibration_);
    comedi_close(device_);
    throw;
  }
}

ComediBackend::~ComediBackend() {
  writeSafeState(*this);  // the last line of defence: HardwareDrive has done it already
  if (calibration_ != nullptr) comedi_cleanup_calibration(calibration_);
  comedi_close(device_);
}

void ComediBackend::openDevice(const BridgeConfig& config) {
  device_ = comedi_open(device_path_.c_str());
  if (device_ == nullptr) {
    throw std::runtime_error("cannot open the Comedi device " + device_path_ + ": " +
                             comediError());
  }
  const char* board = comedi_get_board_name(device_);
  description_ = "comedi " + device_path_ + " (" + (board ? board : "unknown board") + ")";
  if (!config.use_calibration) return;
  // Boards with software calibration keep a file written by comedi_soft_calibrate;
  // without one the hardware calibration (or the nominal range) is used.
  char* path = comedi_get_default_calibration_path(device_);
  if (path != nullptr && std::filesystem::exists(path)) {
    calibration_ = comedi_parse_calibration_file(path);
  }
  std::free(path);
}

[[noreturn]] void ComediBackend::setupFailed(const std::string& what,
                                             const ComediChannel& at) const {
  throw std::runtime_error(device_path_ + " subdevice " + std::to_string(at.subdevice) +
                           " channel " + std::to_string(at.channel) + ": " + what);
}

void ComediBackend::setUpAnalogOut(Joint& j) {
  const ComediChannel& at = j.config.analog_out;
  const auto subd = static_cast<unsigned>(at.subdevice);
  const auto chan = static_cast<unsigned>(at.channel);
  if (comedi_get_subdevice_type(device_, subd) != COMEDI_SUBD_AO) {
    setupFailed("not an analog output subdevice (" + j.config.name + ")", at);
  }
  const double r = j.config.output_range_v;
  const int range = comedi_find_range(device_, subd, chan, UNIT_volt, -r, r);
  if (range < 0) setupFailed("no output range covers +-" + std::to_string(r) + " V", at);
  j.range = static_cast<unsigned>(range);
  j.maxdata = comedi_get_maxdata(device_, subd, chan);
  const int got = calibration_ != nullptr
                      ? comedi_get_softcal_converter(subd, chan, j.range, COMEDI_FROM_PHYSICAL,
                                                     calibration_, &j.to_code)
                      : comedi_get_hardcal_converter(device_, subd, chan, j.range,
                                                     COMEDI_FROM_PHYSICAL, &j.to_code);
  if (got < 0) setupFailed("no volts-to-code conversion: " + comediError(), at);
}

void ComediBackend::setUpCounter(Joint& j) {
  const ComediChannel& at = j.config.encoder;
  const auto subd = static_cast<unsigned>(at.subdevice);
  const auto chan = static_cast<unsigned>(at.channel);
  if (comedi_get_subdevice_type(device_, subd) != COMEDI_SUBD_COUNTER) {
    setupFailed("not a counter subdevice (encoder of " + j.config.name + ")", at);
  }
  // Quadrature X4, counting up and down by the A/B phases; the index pulse (A and B
  // high) reloads the counter when asked.
  unsigned mode =
      NI_GPCT_COUNTING_MODE_QUADRATURE_X4_BITS | NI_GPCT_COUNTING_DIRECTION_HW_UP_DOWN_BITS;
  if (j.config.index) mode |= NI_GPCT_INDEX_ENABLE_BIT | NI_GPCT_INDEX_PHASE_HIGH_A_HIGH_B_BITS;
  if (comedi_set_counter_mode(device_, subd, chan, mode) < 0) {
    setupFailed("cannot set quadrature mode: " + comediError(), at);
  }
  if (comedi_arm_channel(device_, subd, chan, NI_GPCT_ARM_IMMEDIATE) < 0) {
    setupFailed("cannot arm the counter: " + comediError(), at);
  }
  j.counter_mask = comedi_get_maxdata(device_, subd, chan);
  if (comedi_data_read(device_, subd, chan, 0, AREF_GROUND, &j.last_raw) < 0) {
    setupFailed("cannot read the counter: " + comediError(), at);
  }
  // Read as signed, so that a joint below its power-up pose reads negative, not 2^32 - k.
  const uint64_t span = uint64_t{j.counter_mask} + 1;
  j.counter = static_cast<int64_t>(j.last_raw);
  if (j.counter >= static_cast<int64_t>(span / 2)) j.counter -= static_cast<int64_t>(span);
  j.zero = j.config.zero_counts.value_or(j.counter);
}

void ComediBackend::setUpLine(const DigitalLine& line, bool output, const std::string& what) {
  const auto subd = static_cast<unsigned>(line.at.subdevice);
  const int type = comedi_get_subdevice_type(device_, subd);
  const bool ok =
      type == COMEDI_SUBD_DIO || (output ? type == COMEDI_SUBD_DO : type == COMEDI_SUBD_DI);
  if (!ok)
    setupFailed(std::string("not a digital ") + (output ? "output" : "input") + " (" + what + ")",
                line.at);
  if (type == COMEDI_SUBD_DIO &&
      comedi_dio_config(device_, subd, static_cast<unsigned>(line.at.channel),
                        output ? COMEDI_OUTPUT : COMEDI_INPUT) < 0) {
    setupFailed("cannot configure " + what + ": " + comediError(), line.at);
  }
}

bool ComediBackend::fail(const char* what, int subdevice, int channel) {
  std::snprintf(error_.data(), error_.size(), "%s on subdevice %d channel %d: %s", what, subdevice,
                channel, comedi_strerror(comedi_errno()));
  return false;
}

bool ComediBackend::readInputs(IoInputs& in) {
  for (size_t k = 0; k < joints_.size(); ++k) {
    Joint& j = joints_[k];
    lsampl_t raw = 0;
    const ComediChannel& at = j.config.encoder;
    if (comedi_data_read(device_, static_cast<unsigned>(at.subdevice),
                         static_cast<unsigned>(at.channel), 0, AREF_GROUND, &raw) < 0) {
      return fail("counter read", at.subdevice, at.channel);
    }
    // The step since the last read, modulo the counter's width: wraps are invisible.
    const uint64_t span = uint64_t{j.counter_mask} + 1;
    auto step = static_cast<int64_t>((uint64_t{raw} - j.last_raw) & j.counter_mask);
    if (step >= static_cast<int64_t>(span / 2)) step -= static_cast<int64_t>(span);
    j.last_raw = raw;
    j.counter += step;
    in.counter[k] = j.counter;
    in.counts[k] = (j.counter - j.zero) * j.config.direction;
  }
  unsigned bit = 0;
  if (comedi_dio_read(device_, static_cast<unsigned>(estop_.at.subdevice),
                      static_cast<unsigned>(estop_.at.channel), &bit) < 0) {
    in.estop_pressed = true;  // an unreadable e-stop chain counts as open
    return fail("e-stop read", estop_.at.subdevice, estop_.at.channel);
  }
  in.estop_pressed = (bit != 0) == estop_.active_high;
  return true;
}

bool ComediBackend::writeVoltage(int joint, double volts) {
  const Joint& j = joints_[static_cast<size_t>(joint)];
  const double code = std::round(comedi_from_physical(volts, &j.to_code));
  const auto data = static_cast<lsampl_t>(std::fmax(0.0, std::fmin(code, j.maxdata)));
  const ComediChannel& at = j.config.analog_out;
  if (comedi_data_write(device_, static_cast<unsigned>(at.subdevice),
                        static_cast<unsigned>(at.channel), j.range, AREF_GROUND, data) < 0) {
    return fail("analog write", at.subdevice, at.channel);
  }
  return true;
}

bool ComediBackend::writeLine(const DigitalLine& line, bool active) {
  const unsigned bit = active == line.active_high ? 1u : 0u;
  if (comedi_dio_write(device_, static_cast<unsigned>(line.at.subdevice),
                       static_cast<unsigned>(line.at.channel), bit) < 0) {
    return fail("digital write", line.at.subdevice, line.at.channel);
  }
  return true;
}

bool ComediBackend::writeEnable(int joint, bool on) {
  return writeLine(joints_[static_cast<size_t>(joint)].config.enable, on);
}

bool ComediBackend::writeBrake(int joint, bool engaged) {
  return writeLine(joints_[static_cast<size_t>(joint)].config.brake_release, !engaged);
}

}  // namespace hil::bridge
