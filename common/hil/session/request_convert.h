#pragma once
// The session requests and replies (session_requests.h) <-> hil.v3 (session.proto): what
// the session channel converts, once per request, so that handlers see plain types.
#include "hil/session/session_requests.h"
#include "hil/v3/session.pb.h"

namespace hil::session {

Request fromProto(const v3::SessionRequest& r);
// Fills the reply's oneof (its request_id is the channel's). A telemetry snapshot whose
// record does not parse becomes an INTERNAL error.
void toProto(const Reply& r, v3::SessionReply* out);

void toProto(const WrenchSetting& w, v3::WrenchProfile* out);
WrenchSetting fromProto(const v3::WrenchProfile& p);

}  // namespace hil::session
