"""/sim/world_state at the physics rate without re-serialising ~100 unchanged bodies every step.

Each body's serialised bytes are cached under a key of its pose and state; only bodies that moved
(the UAVs, falling or carried bricks) are serialised again.  The message published is an ordinary
wall_building/WorldState on the wire.
"""
import struct

from wall_building.msg import Body, WorldState

from .conversions import pose_msg, vector3

_TYPE = {k[len('TYPE_'):]: getattr(Body, k) for k in dir(Body) if k.startswith('TYPE_')}
_STATE = {k[len('STATE_'):]: getattr(Body, k) for k in dir(Body) if k.startswith('STATE_')}


def body_msg(b):
    """A Body message from one entry of ``Environment.bodies()`` (or a UAV entry)."""
    t, s = b['type'], b['state']
    if t not in _TYPE:
        raise ValueError(f'body {b["name"]!r}: unknown type {t!r} (msg/Body.msg TYPE_*)')
    if s not in _STATE:
        raise ValueError(f'body {b["name"]!r}: unknown state {s!r} (msg/Body.msg STATE_*)')
    return Body(name=b['name'], type=_TYPE[t], state=_STATE[s], pose=pose_msg(b['center'], b['rotation']),
                size=vector3(b['size']), attached_to=b.get('attached_to') or '')


def body_bytes(b):
    """The serialised wall_building/Body of ``b`` (as ``body_msg(b).serialize`` writes it, ~5x
    cheaper: one struct.pack)."""
    t, s = _TYPE.get(b['type']), _STATE.get(b['state'])
    if t is None or s is None:
        body_msg(b)   # raises the error naming the body
    name, att = b['name'].encode(), (b.get('attached_to') or '').encode()
    c, q, z = b['center'], b['rotation'], b['size']
    return struct.pack(f'<I{len(name)}sBB10dI{len(att)}s', len(name), name, t, s,
                       float(c[0]), float(c[1]), float(c[2]), float(q[0]), float(q[1]), float(q[2]), float(q[3]),
                       float(z[0]), float(z[1]), float(z[2]), len(att), att)


def blob_of(bodies):
    """(bytes, count) of ``bodies`` serialised without the cache (for bodies that move every step)."""
    return b''.join(body_bytes(b) for b in bodies), len(bodies)


class CachedWorldState(WorldState):
    """A WorldState whose body list is a pre-serialised blob (see :class:`WorldStateCache`)."""
    __slots__ = ['_blob', '_count']

    def serialize(self, buff):
        h = self.header
        frame = h.frame_id.encode()
        buff.write(struct.pack('<3I', h.seq, h.stamp.secs, h.stamp.nsecs))
        buff.write(struct.pack('<I', len(frame)) + frame)
        buff.write(struct.pack('<I', self._count))
        buff.write(self._blob)


class WorldStateCache:
    """Builds CachedWorldState messages, serialising only the bodies that changed."""

    def __init__(self):
        self._cache = {}

    def blob(self, bodies):
        """(bytes, count) of the serialised ``bodies``; unchanged bodies come from the cache."""
        parts = []
        for b in bodies:
            key = (b['state'], tuple(round(float(c), 6) for c in b['center']),
                   tuple(round(float(c), 7) for c in b['rotation']), b.get('attached_to') or '')
            hit = self._cache.get(b['name'])
            if hit is None or hit[0] != key:
                hit = (key, body_bytes(b))
                self._cache[b['name']] = hit
            parts.append(hit[1])
        return b''.join(parts), len(parts)

    @staticmethod
    def assemble(stamp, blobs):
        """A CachedWorldState stamped ``stamp`` whose bodies are the concatenated ``blobs``."""
        m = CachedWorldState()
        m.header.stamp, m.header.frame_id = stamp, 'world'
        m._blob = b''.join(b for b, _ in blobs)
        m._count = sum(n for _, n in blobs)
        return m

    def message(self, stamp, bodies):
        return self.assemble(stamp, [self.blob(bodies)])
