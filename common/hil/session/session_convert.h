#pragma once
// The session replies' plain types <-> hil.v1 (session.proto).
#include "hil/session/session_types.h"
#include "hil/v1/session.pb.h"

namespace hil {

void toProto(const DaemonStatus& s, v1::StatusReply* out);
DaemonStatus fromProto(const v1::StatusReply& s);
TruthPage fromProto(const v1::GroundTruthReply& g);
RecordingState fromProto(const v1::RecordingReply& r);
EventPage fromProto(const v1::EventsReply& e);

}  // namespace hil
