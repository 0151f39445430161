"""The channels hil-web serves and hilctl's MCAP export writes: one definition, so that
the live stream and a recording carry the same topics, schemas and messages.

  /hil/period          hil.v3.PeriodRecord, every period (command, feedback, truth)
  /hil/status          hil.v3.StatusReply, the daemon's status (live only: polled)
  /tf                  foxglove.FrameTransforms, the true arm and the encoders' arm
  /robot_description   hil.web.v1.RobotDescription, the URDF (latched)
  /hil/contour_error   hil.web.v1.ContourError, with --program (live only)
  /hil/drive_event     hil.v3.DriveEvent (recordings only)
  /hil/session_event   hil.v3.SessionEvent (recordings only)
"""
import base64

from google.protobuf import descriptor_pb2, timestamp_pb2  # noqa: F401

import hil_web  # noqa: F401  (sys.path)
from hil.v3 import session_pb2, telemetry_pb2
from foxglove import FrameTransforms_pb2
from hil.web.v1 import robot_description_pb2

ENCODER_PREFIX = "encoder/"


def file_descriptor_set(message_class):
    """The FileDescriptorSet of a message's file and every file it imports, dependencies
    first (what Foxglove's protobuf channels and MCAP schemas carry)."""
    out = descriptor_pb2.FileDescriptorSet()
    seen = set()

    def add(fd):
        if fd.name in seen:
            return
        seen.add(fd.name)
        for dep in fd.dependencies:
            add(dep)
        proto = out.file.add()
        fd.CopyToProto(proto)

    add(message_class.DESCRIPTOR.file)
    return out.SerializeToString()


class Channel:
    def __init__(self, cid, topic, message_class, latched=False):
        self.id = cid
        self.topic = topic
        self.message_class = message_class
        self.schema_name = message_class.DESCRIPTOR.full_name
        self.schema = file_descriptor_set(message_class)
        self.latched = latched

    def advertisement(self):
        return {"id": self.id, "topic": self.topic, "encoding": "protobuf",
                "schemaName": self.schema_name, "schemaEncoding": "protobuf",
                "schema": base64.b64encode(self.schema).decode()}


PERIOD = Channel(1, "/hil/period", telemetry_pb2.PeriodRecord)
STATUS = Channel(2, "/hil/status", session_pb2.StatusReply, latched=True)
TF = Channel(3, "/tf", FrameTransforms_pb2.FrameTransforms)
ROBOT = Channel(4, "/robot_description", robot_description_pb2.RobotDescription, latched=True)
DRIVE_EVENT = Channel(5, "/hil/drive_event", telemetry_pb2.DriveEvent)
SESSION_EVENT = Channel(6, "/hil/session_event", telemetry_pb2.SessionEvent)
CONTOUR = Channel(7, "/hil/contour_error", robot_description_pb2.ContourError)

LIVE = [PERIOD, STATUS, TF, ROBOT, CONTOUR]
RECORDED = [PERIOD, TF, ROBOT, DRIVE_EVENT, SESSION_EVENT]


def robot_description(scenario, sensors=()):
    m = robot_description_pb2.RobotDescription()
    m.robot_name = scenario.robot.name or ""
    m.urdf = scenario.urdf_text
    m.joint_names.extend(j.name for j in scenario.robot.movable)
    m.rad_per_count.extend(scenario.rad_per_count)
    m.emulator_config_path = scenario.config_path
    m.encoder_frame_prefix = ENCODER_PREFIX
    for s in sensors:
        m.sensor_names.append(s.get("name", ""))
        m.sensor_kinds.append(s.get("kind", ""))
    return m.SerializeToString()


def frame_transforms(scenario, record, stamp_ns):
    """/tf for one period: the URDF's joints at the true link angles, and the same tree
    under ENCODER_PREFIX at the angles the motor encoders give (hung on the true root)."""
    m = FrameTransforms_pb2.FrameTransforms()
    robot = scenario.robot
    trees = [robot.transforms(list(record.link_position_rad))]
    if record.HasField("feedback") and record.feedback.encoder_counts:
        q_enc = scenario.encoder_angles(record.feedback.encoder_counts)
        root = [(robot.root_link, ENCODER_PREFIX + robot.root_link, (0.0, 0.0, 0.0),
                 (0.0, 0.0, 0.0, 1.0))]
        trees.append(root + robot.transforms(q_enc, ENCODER_PREFIX))
    for tree in trees:
        for parent, child, t, r in tree:
            tf = m.transforms.add()
            tf.timestamp.seconds, tf.timestamp.nanos = divmod(stamp_ns, 1_000_000_000)
            tf.parent_frame_id = parent
            tf.child_frame_id = child
            tf.translation.x, tf.translation.y, tf.translation.z = t
            tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w = r
    return m.SerializeToString()


def contour_error(path, record):
    m = robot_description_pb2.ContourError()
    m.sequence = record.sequence
    m.emulator_time_ns = record.feedback.emulator_time_ns
    f = record.flange_position_m
    m.error_m = path.distance((f.x, f.y, f.z))
    return m.SerializeToString()
