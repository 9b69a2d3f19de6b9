"""Shared by the trial-bag analysis scripts (scripts/analysis/*.py; docs/trial.md "Reading a
trial's bag"): nearest-in-time lookups, yaw, positions along / across a channel."""
import bisect
import math


def yaw(q):
    """Yaw [rad] of a geometry_msgs/Quaternion."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def nearest(ts, xs, t):
    """The xs entry whose time in the sorted ts is nearest t (None when empty)."""
    if not ts:
        return None
    i = min(bisect.bisect_left(ts, t), len(ts) - 1)
    if i > 0 and abs(ts[i - 1] - t) < abs(ts[i] - t):
        i -= 1
    return xs[i]


def channel_coords(arena, x, y):
    """(channel, along from its start, lateral) [m] of (x, y) in the channel it lies nearest across."""
    best = None
    for c in arena.channels:
        vx, vy = x - c.start[0], y - c.start[1]
        a = vx * c.direction[0] + vy * c.direction[1]
        lat = -vx * c.direction[1] + vy * c.direction[0]
        if best is None or abs(lat) < abs(best[2]):
            best = (c, a, lat)
    return best


def body_frame(heading, dx, dy):
    """A world offset (dx, dy) in the body frame of the given heading (x forward, y left)."""
    c, s = math.cos(heading), math.sin(heading)
    return c * dx + s * dy, -s * dx + c * dy
