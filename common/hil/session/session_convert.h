#pragma once
// The session replies' plain types <-> hil.v3 (session.proto).
#include "hil/session/session_types.h"
#include "hil/v3/session.pb.h"

namespace hil {

void toProto(const DaemonStatus& s, v3::StatusReply* out);
DaemonStatus fromProto(const v3::StatusReply& s);
TruthPage fromProto(const v3::GroundTruthReply& g);
RecordingState fromProto(const v3::RecordingReply& r);
EventPage fromProto(const v3::EventsReply& e);

}  // namespace hil
