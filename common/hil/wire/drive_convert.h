#pragma once
// Plain drive frames <-> their protobuf messages, for the codecs and the recorders that
// carry them. Filling an arena-allocated message does not touch the heap.
#include "hil/v3/drive.pb.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil {

void toProto(const DriveCommandFrame& f, v3::DriveCommand* m);
void toProto(const DriveFeedbackFrame& f, v3::DriveFeedback* m);
void toProto(const SensorInfo& s, v3::SensorInfo* m);
SensorInfo fromProto(const v3::SensorInfo& m);
// False, with `error` set, when the message does not fit the plain frame.
bool fromProto(const v3::DriveCommand& m, DriveCommandFrame& f, WireError& error);
bool fromProto(const v3::DriveFeedback& m, DriveFeedbackFrame& f, WireError& error);

}  // namespace hil
