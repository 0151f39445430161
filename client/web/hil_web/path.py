"""A program's commanded path as lines and circles (metres), for the contour error: the
distance from the flange to the nearest point of it. The first segment's start is
wherever the arm stood, so a path begins at the first segment's end, and the approach
to it is no contour error: the error counts from the arm's arrival (within ARRIVAL_M
of the path's start) until the next reset."""
import math

import yaml


# Arrived at the path's start: beyond an as-built unit's absolute error (about 3 mm on
# the DOB-DPF unit) and far inside an approach move (tens to hundreds of mm).
ARRIVAL_M = 0.010


class PathError(RuntimeError):
    pass


def _point(seg, key, path):
    try:
        x, y, z = (float(v) / 1000.0 for v in seg[key])
    except (KeyError, TypeError, ValueError) as e:
        raise PathError(f"{path}: a {seg.get('type')} segment without a {key} of 3 numbers") from e
    return (x, y, z)


def _segment_distance(p, a, b):
    ab = [b[i] - a[i] for i in range(3)]
    ap = [p[i] - a[i] for i in range(3)]
    n2 = sum(c * c for c in ab)
    t = 0.0 if n2 == 0 else max(0.0, min(1.0, sum(ab[i] * ap[i] for i in range(3)) / n2))
    return math.dist(p, [a[i] + t * ab[i] for i in range(3)])


def _circle_distance(p, center, radius):
    """A circle in the plane z = center z (the programs' circles are in the xy plane)."""
    rho = math.hypot(p[0] - center[0], p[1] - center[1])
    return math.hypot(rho - radius, p[2] - center[2])


class Path:
    def __init__(self, program_file):
        try:
            with open(program_file) as f:
                doc = yaml.safe_load(f) or {}
        except OSError as e:
            raise PathError(f"{program_file}: {e.strerror}") from e
        segments = (doc.get("program") or {}).get("segments") or []
        if not segments:
            raise PathError(f"{program_file}: no program.segments")
        self.lines, self.circles = [], []
        self.start = None  # the first segment's end: the path begins there
        here = None
        for seg in segments:
            kind = seg.get("type")
            if kind in ("linear", "quintic"):
                to = _point(seg, "to_mm", program_file)
                if here is not None:
                    self.lines.append((here, to))
                here = to
                self.start = self.start or to
            elif kind == "circle":
                center = _point(seg, "center_mm", program_file)
                self.circles.append((center, float(seg["radius_mm"]) / 1000.0))
        if not self.lines and not self.circles:
            raise PathError(f"{program_file}: no lines or circles after the first segment")

    def arrived(self, p):
        """Whether the flange at p has reached the path's start."""
        return self.start is None or math.dist(p, self.start) <= ARRIVAL_M

    def distance(self, p):
        d = [_segment_distance(p, a, b) for a, b in self.lines]
        d += [_circle_distance(p, c, r) for c, r in self.circles]
        return min(d)
