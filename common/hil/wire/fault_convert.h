#pragma once
// Fault schedules between their plain form and hil.v1.SetFaultScheduleRequest.
#include "hil/faults/fault_catalogue.h"
#include "hil/v1/session.pb.h"

namespace hil {

void toProto(const FaultScheduleText& s, v1::SetFaultScheduleRequest* req);
FaultScheduleText fromProto(const v1::SetFaultScheduleRequest& req);

}  // namespace hil
