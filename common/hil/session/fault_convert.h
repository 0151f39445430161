#pragma once
// Fault schedules between their plain form and hil.v3.SetFaultScheduleRequest (a session
// request: session/ converts it, so that wire/ stays below faults/).
#include "hil/faults/fault_catalogue.h"
#include "hil/v3/session.pb.h"

namespace hil {

void toProto(const FaultScheduleText& s, v3::SetFaultScheduleRequest* req);
FaultScheduleText fromProto(const v3::SetFaultScheduleRequest& req);

}  // namespace hil
