// The daemon status' fields, each declared once: hil_arm::Status (session_types.h) and its
// conversions to and from hil.v3.StatusReply (common/hil/session/session_convert.cpp)
// follow from this list. HIL_ARM_STATUS_FIELD(type, name, initial value), in Status's
// order; `name` is StatusReply's field name too. Only `errors` (a repeated message on the
// wire) is written out by hand. Included, without an include guard, wherever the macro is
// defined; the macro is undefined at the end.
HIL_ARM_STATUS_FIELD(uint32_t, protocol_version, kProtocolVersion)
HIL_ARM_STATUS_FIELD(std::string, robot_name, {})
HIL_ARM_STATUS_FIELD(uint32_t, joint_count, 0)
HIL_ARM_STATUS_FIELD(TimingMode, timing_mode, TimingMode::kLockstep)
HIL_ARM_STATUS_FIELD(int64_t, control_period_ns, 0)
HIL_ARM_STATUS_FIELD(std::string, drive_endpoint, {})
HIL_ARM_STATUS_FIELD(std::string, telemetry_endpoint, {})
HIL_ARM_STATUS_FIELD(std::string, emulator_config_path, {})
HIL_ARM_STATUS_FIELD(uint64_t, step, 0)
HIL_ARM_STATUS_FIELD(int64_t, emulator_time_ns, 0)
HIL_ARM_STATUS_FIELD(bool, controller_connected, false)
HIL_ARM_STATUS_FIELD(std::string, controller_name, {})
HIL_ARM_STATUS_FIELD(bool, drives_enabled, false)
HIL_ARM_STATUS_FIELD(double, payload_kg, 0.0)
HIL_ARM_STATUS_FIELD(uint64_t, commands_applied, 0)
HIL_ARM_STATUS_FIELD(uint64_t, commands_rejected, 0)
// realtime: periods that started after the next deadline
HIL_ARM_STATUS_FIELD(uint64_t, late_periods, 0)
HIL_ARM_STATUS_FIELD(uint64_t, watchdog_trips, 0)
// periods without a valid command (what the watchdog counts)
HIL_ARM_STATUS_FIELD(uint64_t, missed_periods, 0)
HIL_ARM_STATUS_FIELD(uint64_t, commands_lost, 0)  // by the drive channel's faults
// reordered or duplicated commands the drives ignored
HIL_ARM_STATUS_FIELD(uint64_t, stale_deliveries, 0)
// periods with a fresh command, of the last 100
HIL_ARM_STATUS_FIELD(double, command_success_rate, 1.0)
HIL_ARM_STATUS_FIELD(uint64_t, malformed_messages, 0)
HIL_ARM_STATUS_FIELD(uint64_t, dropped_feedback, 0)  // frames a controller did not read in time
HIL_ARM_STATUS_FIELD(bool, recording, false)
HIL_ARM_STATUS_FIELD(std::string, recording_path, {})
// why the last recording stopped by itself
HIL_ARM_STATUS_FIELD(std::string, recording_stop_reason, {})
HIL_ARM_STATUS_FIELD(bool, recording_failed, false)  // on a write the disk refused
HIL_ARM_STATUS_FIELD(uint32_t, fault_word, 0)        // fault_bit, latched until a fault reset
HIL_ARM_STATUS_FIELD(uint32_t, faults_scheduled, 0)
HIL_ARM_STATUS_FIELD(uint64_t, restarts, 0)
HIL_ARM_STATUS_FIELD(uint64_t, auth_refused, 0)  // connections refused by the CURVE allow-list
// requests of clients that did not read
HIL_ARM_STATUS_FIELD(uint64_t, session_replies_dropped, 0)
// hil-emulator or hil-bridge
HIL_ARM_STATUS_FIELD(ServerKind, server_kind, ServerKind::kUnspecified)
HIL_ARM_STATUS_FIELD(std::string, drive_interface, {})  // what the drives are (the Hello's)
HIL_ARM_STATUS_FIELD(uint32_t, watchdog_periods, 0)
HIL_ARM_STATUS_FIELD(uint64_t, io_errors, 0)  // hil-bridge: failed board reads and writes
#undef HIL_ARM_STATUS_FIELD
