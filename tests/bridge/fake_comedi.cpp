#include "fake_comedi.h"

#include <comedilib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace hil::bridge::test {

namespace {
FakeComedi g_board;
comedi_range g_ranges[2] = {{-10.0, 10.0, UNIT_volt}, {-5.0, 5.0, UNIT_volt}};
int g_errno = 0;
int g_device_token = 0;  // comedi_t* is opaque: any non-null address
int g_calibration_token = 0;

void record(const std::string& call) {
  g_board.calls.push_back(call);
}
std::string args(std::initializer_list<long long> values) {
  std::string s;
  for (long long v : values) s += (s.empty() ? "" : ",") + std::to_string(v);
  return s;
}
}  // namespace

FakeComedi& fakeComedi() {
  return g_board;
}
void resetFakeComedi() {
  g_board = FakeComedi{};
}

std::vector<std::string> FakeComedi::only(const std::string& prefix) const {
  std::vector<std::string> out;
  for (const auto& c : calls) {
    if (c.rfind(prefix, 0) == 0) out.push_back(c);
  }
  return out;
}

}  // namespace hil::bridge::test

using hil::bridge::test::g_board;

extern "C" {

comedi_t* comedi_open(const char* fn) {
  hil::bridge::test::record(std::string("comedi_open(") + fn + ")");
  if (g_board.fail_open) {
    hil::bridge::test::g_errno = 2;
    return nullptr;
  }
  return reinterpret_cast<comedi_t*>(&hil::bridge::test::g_device_token);
}
int comedi_close(comedi_t*) {
  hil::bridge::test::record("comedi_close()");
  return 0;
}
int comedi_errno(void) {
  return hil::bridge::test::g_errno;
}
const char* comedi_strerror(int errnum) {
  return errnum == 2 ? "No such device" : "fake error";
}
const char* comedi_get_board_name(comedi_t*) {
  return "fake_6259";
}

int comedi_get_subdevice_type(comedi_t*, unsigned int subd) {
  return subd == 1    ? COMEDI_SUBD_AO
         : subd == 2  ? COMEDI_SUBD_DIO
         : subd == 11 ? COMEDI_SUBD_COUNTER
                      : COMEDI_SUBD_UNUSED;
}
lsampl_t comedi_get_maxdata(comedi_t*, unsigned int subd, unsigned int) {
  return subd == 1 ? 65535u : 0xffffffffu;
}
int comedi_find_range(comedi_t*, unsigned int subd, unsigned int chan, unsigned int unit,
                      double min, double max) {
  hil::bridge::test::record("comedi_find_range(" + hil::bridge::test::args({subd, chan, unit}) +
                            "," + std::to_string(min) + "," + std::to_string(max) + ")");
  // The smallest range that covers [min, max], as comedilib picks it.
  for (int r = 1; r >= 0; --r) {
    if (hil::bridge::test::g_ranges[r].min <= min && hil::bridge::test::g_ranges[r].max >= max)
      return r;
  }
  return -1;
}

char* comedi_get_default_calibration_path(comedi_t*) {
  // The test's own binary stands in for a file that exists.
  return strdup(g_board.calibration_file ? "/proc/self/exe" : "/nonexistent/comedi-calibration");
}
comedi_calibration_t* comedi_parse_calibration_file(const char* path) {
  hil::bridge::test::record(std::string("comedi_parse_calibration_file(") + path + ")");
  return reinterpret_cast<comedi_calibration_t*>(&hil::bridge::test::g_calibration_token);
}
void comedi_cleanup_calibration(comedi_calibration_t*) {
  hil::bridge::test::record("comedi_cleanup_calibration()");
}

// Nominal: 0 V at mid-scale, 3276.75 codes per volt on the ±10 V range; the calibration
// file moves the zero by 12 codes.
static void linear(unsigned range, double offset, comedi_polynomial_t* p) {
  const double codes_per_v = 65535.0 / (2.0 * hil::bridge::test::g_ranges[range].max);
  p->order = 1;
  p->expansion_origin = 0.0;
  p->coefficients[0] = 32767.5 + offset;
  p->coefficients[1] = codes_per_v;
}
int comedi_get_softcal_converter(unsigned subd, unsigned chan, unsigned range,
                                 enum comedi_conversion_direction dir, const comedi_calibration_t*,
                                 comedi_polynomial_t* p) {
  hil::bridge::test::record("comedi_get_softcal_converter(" +
                            hil::bridge::test::args({subd, chan, range, dir}) + ")");
  linear(range, 12.0, p);
  return 0;
}
int comedi_get_hardcal_converter(comedi_t*, unsigned subd, unsigned chan, unsigned range,
                                 enum comedi_conversion_direction dir, comedi_polynomial_t* p) {
  hil::bridge::test::record("comedi_get_hardcal_converter(" +
                            hil::bridge::test::args({subd, chan, range, dir}) + ")");
  linear(range, 0.0, p);
  return 0;
}
lsampl_t comedi_from_physical(double data, const comedi_polynomial_t* p) {
  double code = 0.0, x = 1.0;
  for (unsigned i = 0; i <= p->order; ++i, x *= data - p->expansion_origin) {
    code += p->coefficients[i] * x;
  }
  return static_cast<lsampl_t>(std::llround(code));
}

int comedi_set_counter_mode(comedi_t*, unsigned subd, unsigned chan, unsigned mode) {
  hil::bridge::test::record("comedi_set_counter_mode(" +
                            hil::bridge::test::args({subd, chan, mode}) + ")");
  return 0;
}
int comedi_arm_channel(comedi_t*, unsigned subd, unsigned chan, unsigned source) {
  hil::bridge::test::record("comedi_arm_channel(" + hil::bridge::test::args({subd, chan, source}) +
                            ")");
  return 0;
}
int comedi_data_read(comedi_t*, unsigned int subd, unsigned int chan, unsigned int range,
                     unsigned int aref, lsampl_t* data) {
  hil::bridge::test::record("comedi_data_read(" +
                            hil::bridge::test::args({subd, chan, range, aref}) + ")");
  *data = g_board.counter_value[static_cast<int>(chan)];
  return 1;
}
int comedi_data_write(comedi_t*, unsigned int subd, unsigned int chan, unsigned int range,
                      unsigned int aref, lsampl_t data) {
  hil::bridge::test::record("comedi_data_write(" +
                            hil::bridge::test::args({subd, chan, range, aref, data}) + ")");
  if (static_cast<int>(chan) == g_board.fail_data_write_channel) {
    hil::bridge::test::g_errno = 5;
    return -1;
  }
  return 1;
}
int comedi_dio_config(comedi_t*, unsigned int subd, unsigned int chan, unsigned int dir) {
  hil::bridge::test::record("comedi_dio_config(" + hil::bridge::test::args({subd, chan, dir}) +
                            ")");
  return 1;
}
int comedi_dio_read(comedi_t*, unsigned int subd, unsigned int chan, unsigned int* bit) {
  hil::bridge::test::record("comedi_dio_read(" + hil::bridge::test::args({subd, chan}) + ")");
  *bit = g_board.estop_bit;
  return 1;
}
int comedi_dio_write(comedi_t*, unsigned int subd, unsigned int chan, unsigned int bit) {
  hil::bridge::test::record("comedi_dio_write(" + hil::bridge::test::args({subd, chan, bit}) + ")");
  return 1;
}

}  // extern "C"
