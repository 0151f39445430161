#pragma once
// Plain drive frames <-> their protobuf messages, for the codecs and the recorders that
// carry them. Filling an arena-allocated message does not touch the heap.
#include "hil/v1/drive.pb.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil {

void toProto(const DriveCommandFrame& f, v1::DriveCommand* m);
void toProto(const DriveFeedbackFrame& f, v1::DriveFeedback* m);
void toProto(const SensorInfo& s, v1::SensorInfo* m);
SensorInfo fromProto(const v1::SensorInfo& m);
// False, with `error` set, when the message does not fit the plain frame.
bool fromProto(const v1::DriveCommand& m, DriveCommandFrame& f, WireError& error);
bool fromProto(const v1::DriveFeedback& m, DriveFeedbackFrame& f, WireError& error);

}  // namespace hil
