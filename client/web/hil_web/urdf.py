"""The URDF's kinematic tree and each joint's transform at an angle, as parent->child
frame transforms (translation, quaternion x y z w): what /tf carries."""
import math
import xml.etree.ElementTree as ET


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quat_from_rpy(roll, pitch, yaw):
    """URDF's rpy: fixed axes x, then y, then z (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def quat_axis_angle(axis, angle):
    n = math.sqrt(sum(c * c for c in axis)) or 1.0
    s = math.sin(angle / 2) / n
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2))


def _floats(text, default):
    return tuple(float(v) for v in text.split()) if text else default


class Joint:
    def __init__(self, el):
        self.name = el.get("name")
        self.type = el.get("type")
        self.parent = el.find("parent").get("link")
        self.child = el.find("child").get("link")
        origin = el.find("origin")
        xyz = origin.get("xyz") if origin is not None else None
        rpy = origin.get("rpy") if origin is not None else None
        self.xyz = _floats(xyz, (0.0, 0.0, 0.0))
        self.rotation = quat_from_rpy(*_floats(rpy, (0.0, 0.0, 0.0)))
        axis = el.find("axis")
        self.axis = _floats(axis.get("xyz") if axis is not None else None, (1.0, 0.0, 0.0))

    @property
    def movable(self):
        return self.type in ("revolute", "continuous", "prismatic")

    def transform(self, q):
        """(translation, rotation) of the child frame in the parent frame at position q."""
        if self.type in ("revolute", "continuous"):
            return self.xyz, quat_mul(self.rotation, quat_axis_angle(self.axis, q))
        if self.type == "prismatic":
            # the axis is in the joint frame: rotate it into the parent frame
            ax = _rotate(self.rotation, self.axis)
            return tuple(o + a * q for o, a in zip(self.xyz, ax)), self.rotation
        return self.xyz, self.rotation


def _rotate(qr, v):
    p = quat_mul(quat_mul(qr, (v[0], v[1], v[2], 0.0)), (-qr[0], -qr[1], -qr[2], qr[3]))
    return p[:3]


class Robot:
    def __init__(self, urdf_text):
        root = ET.fromstring(urdf_text)
        self.name = root.get("name")
        self.joints = [Joint(el) for el in root.findall("joint")]
        children = {j.child for j in self.joints}
        links = [el.get("name") for el in root.findall("link")]
        roots = [name for name in links if name not in children]
        self.root_link = roots[0] if roots else links[0]
        self.movable = [j for j in self.joints if j.movable]

    def transforms(self, positions, prefix=""):
        """[(parent, child, translation, rotation)] for every joint; the movable joints
        take `positions` in URDF order (missing ones at 0)."""
        out = []
        i = 0
        for j in self.joints:
            q = 0.0
            if j.movable:
                q = positions[i] if i < len(positions) else 0.0
                i += 1
            t, r = j.transform(q)
            out.append((prefix + j.parent, prefix + j.child, t, r))
        return out
