#include "hil/session/fault_convert.h"

namespace hil {

void toProto(const FaultScheduleText& s, v3::SetFaultScheduleRequest* req) {
  req->set_seed(s.seed);
  for (const auto& f : s.faults) {
    v3::FaultSpec* p = req->add_faults();
    p->set_kind(f.kind);
    p->set_at_time_ns(f.at_time_ns);
    p->set_at_sequence(f.at_sequence);
    p->set_duration_s(f.duration_s);
    p->set_period_s(f.period_s);
    for (const auto& [k, v] : f.parameters) (*p->mutable_parameters())[k] = v;
  }
}

FaultScheduleText fromProto(const v3::SetFaultScheduleRequest& req) {
  FaultScheduleText s;
  s.seed = req.seed();
  for (const auto& p : req.faults()) {
    FaultSpecText f;
    f.kind = p.kind();
    f.at_time_ns = p.at_time_ns();
    f.at_sequence = p.at_sequence();
    f.duration_s = p.duration_s();
    f.period_s = p.period_s();
    for (const auto& [k, v] : p.parameters()) f.parameters[k] = v;
    s.faults.push_back(std::move(f));
  }
  return s;
}

}  // namespace hil
