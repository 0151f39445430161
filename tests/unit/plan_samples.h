#pragma once
// Every sample of a short plan in a vector, for tests that look at the whole reference.
#include <vector>

#include "hil/ctl/trajectory/reference_stream.h"

namespace hil::test {

inline std::vector<ctl::ReferenceSample> samplesOf(const ctl::Plan& plan) {
  std::vector<ctl::ReferenceSample> out;
  out.reserve(plan.cycles);
  ctl::ReferenceStream stream(plan);
  for (ctl::ReferenceSample s; stream.next(s);) out.push_back(s);
  return out;
}

}  // namespace hil::test
