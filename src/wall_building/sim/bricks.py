"""Brick bodies of the simulated arena: resting, falling, carried, on the wall (ROS-free).

Frame ``world`` (x east, y north, z up), SI units.  A brick is a box (length along its heading,
width 0.2 m, height 0.2 m) with white ferromagnetic plates on its top face.

States: ``RESTING`` (on the ground, a static box or another brick; never moved by contacts),
``FALLING`` (ballistic under gravity, no rotation), ``ATTACHED`` (rigidly held by a UAV's magnet;
posed by the gripper), ``ON_WALL`` (settled in a channel; stays there for the whole trial).

Landing: a falling brick lands on the highest support under its centre (ground z = 0, top of a
static box other than the thin channel wings, top of a resting brick), is then pushed sideways out
of anything it overlaps (minimal footprint translation), and falls on if that moved it off its
support.  Over a UAV wall channel it is captured instead by the stay-or-bounce model below.

Stay-or-bounce model (:func:`bounce_probability`; paper Sec. 8 / Table 2: 7 of 17 released bricks
bounced off the wall: 4 of 11 RED, 3 of 6 GREEN).  It is evaluated once, when the falling brick's
bottom reaches the channel's entry height (layer 1: top of the wings, floor_z + wing_height;
layer 2: the top of the layer-1 brick under its centre), from

* lat: lateral offset [m] of the brick centre from the channel axis,
* psi: heading error [rad] between brick and channel, mod pi, in [0, pi/2],
* v: speed [m/s] the brick will hit the floor with, sqrt(vz^2 + 2 g (bottom - floor)), which grows
  with the release height above the floor,
* the brick's length L and width W.

It bounces for certain when its centre of mass is outside the capture width (|lat| > mouth/2 for
layer 1, > W/2 on top of a brick for layer 2) or when it is too wide across the channel to enter
the mouth (L sin psi + W cos psi > mouth width, layer 1).  Otherwise a corner overhang
``e = |lat| + L/2 sin psi + W/2 cos psi - floor_half`` > 0 means a corner strikes the sloped wing
(layer 1, floor_half = floor_width / 2) or misses the supporting brick (layer 2, floor_half = W/2),
and the brick bounces off with probability ``p = 1 - exp(-(e / e0)^2 * v / v0)``.  A perfectly
aligned release (e <= 0) always stays.  Calibration (Monte Carlo of this very code, repeated in
test_sim_bricks.py): with lat ~ N(0, 0.08 m), psi ~ N(0, 8 deg), release height of the brick bottom
above the floor ~ U(0.05, 0.3) m, released at rest, e0 = 0.08 m and v0 = 1.85 m/s (the impact
speed of a 0.175 m drop) give RED 38 %, GREEN 50 %, 42 % for the paper's 11 RED : 6 GREEN
(3000 releases; paper: 36 %, 50 %, 41 %).

A brick that stays slides to the nearest free position along the channel (at most L/2 + 0.05 m
away, never inside another brick), is centred across the channel, aligned with it, at
floor_z + 0.1 (layer 1) or on a layer-1 brick (layer 2, no third layer) -> ON_WALL.  One that
bounces is thrown outward over the side it leaned to (seeded speed) and lands on the ground beside
the wall.
"""
import math

from .geometry import Box, footprint_mtv
from .types import SimEvent

try:                                           # the arena model's table when it exists
    from ..arena.constants import BRICK_TYPES as _ARENA_TYPES, PLATE_THICKNESS
    BRICK_TABLE = {k: (t.length, t.width, t.height, t.mass, tuple(t.plates))
                   for k, t in _ARENA_TYPES.items()}
except ImportError:                            # pragma: no cover - fallback, same numbers
    PLATE_THICKNESS = 0.006
    BRICK_TABLE = {'RED': (0.30, 0.20, 0.20, 1.0, ((0.0, 0.20, 0.15),)),
                   'GREEN': (0.60, 0.20, 0.20, 1.0, ((0.0, 0.30, 0.15),)),
                   'BLUE': (1.20, 0.20, 0.20, 1.5, ((0.0, 0.30, 0.15),)),
                   'ORANGE': (1.80, 0.20, 0.20, 2.0, ((-0.805, 0.19, 0.15), (0.0, 0.19, 0.15),
                                                      (0.805, 0.19, 0.15)))}

RESTING, FALLING, ATTACHED, ON_WALL = 'RESTING', 'FALLING', 'ATTACHED', 'ON_WALL'
TWO_PI = 2.0 * math.pi


def wrap(a):
    """Angle wrapped to (-pi, pi] [rad]."""
    return a - TWO_PI * math.floor((a + math.pi) / TWO_PI)


def line_angle(a, b):
    """Unsigned angle [rad] in [0, pi/2] between two undirected lines of headings a, b."""
    d = abs(math.fmod(a - b, math.pi))
    return min(d, math.pi - d)


class BrickInit:
    """Initial brick: id, colour 'RED'|'GREEN'|'BLUE'|'ORANGE', center (3,) [m], heading [rad]."""
    __slots__ = ('id', 'colour', 'center', 'heading')

    def __init__(self, id, colour, center, heading):
        self.id, self.colour = str(id), str(colour).upper()
        self.center = tuple(float(v) for v in center)
        self.heading = float(heading)


class ChannelGeom:
    """A UAV wall channel: index, center (2,) [m], heading [rad], length [m], floor_z [m] (top of
    the base block), floor_width, mouth_width (between the wing tops), wing_height [m].
    ``layers[1]``, ``layers[2]``: the bricks ON_WALL in each layer."""

    def __init__(self, index, center, heading, length, floor_z, floor_width, mouth_width,
                 wing_height):
        self.index = int(index)
        self.cx, self.cy = float(center[0]), float(center[1])
        self.heading = float(heading)
        self.c, self.s = math.cos(self.heading), math.sin(self.heading)
        self.length, self.half = float(length), 0.5 * float(length)
        self.floor_z, self.floor_width = float(floor_z), float(floor_width)
        self.mouth_width, self.wing_height = float(mouth_width), float(wing_height)
        self.layers = {1: [], 2: []}

    def local(self, x, y):
        """(along from the centre, lateral to the left) [m] of a world point."""
        dx, dy = x - self.cx, y - self.cy
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy

    def point(self, along, lat):
        """World (x, y) [m] of channel coordinates."""
        return self.cx + self.c * along - self.s * lat, self.cy + self.s * along + self.c * lat


class Brick:
    """One brick body.  ``box`` holds its current pose (for an ATTACHED brick also ``rot``, the full
    3x3 rotation, nested lists); vx, vy, vz [m/s] while FALLING; ``attached_to`` the UAV name;
    ``channel``/``layer``/``along`` (from the channel start, [m]) once ON_WALL; ``supported_by``
    the brick it rests on (or None); ``last_uav`` the UAV that last carried it."""

    def __init__(self, init):
        if init.colour not in BRICK_TABLE:
            raise ValueError('brick %s: unknown colour %r' % (init.id, init.colour))
        self.id, self.colour = init.id, init.colour
        self.length, self.width, self.height, self.mass, self.plates = BRICK_TABLE[init.colour]
        self.box = Box(init.id, 'brick', init.center, init.heading,
                       (self.length, self.width, self.height), init.colour, owner=self)
        self.state = RESTING
        self.vx = self.vy = self.vz = 0.0
        self.attached_to = ''
        self.rot = None
        self.channel, self.layer, self.along = -1, 0, 0.0
        self.supported_by = None
        self.bounced = -1
        self.last_uav = ''
        self.version = 0            # bumped whenever the pose or state changes

    def plate_at(self, lx, ly, margin=0.0):
        """Index of the plate whose rectangle (grown by margin [m]) contains the brick-frame point
        (lx, ly) [m], or -1."""
        for i, (off, pl, pw) in enumerate(self.plates):
            if abs(lx - off) <= 0.5 * pl + margin and abs(ly) <= 0.5 * pw + margin:
                return i
        return -1

    def half_across(self, heading):
        """Half extent [m] of the footprint across a line of the given heading."""
        d = line_angle(self.box.heading, heading)
        return 0.5 * self.length * math.sin(d) + 0.5 * self.width * math.cos(d)

    def set_pose(self, center, heading):
        self.box.set_pose(center, heading)
        self.version += 1


def bounce_probability(lat, psi, v, length, width, layer, ch, e0, v0):
    """(probability [0, 1], reason) that a brick entering channel ``ch`` bounces off (module doc).

    lat [m], psi [rad], v [m/s] impact speed, length/width [m], layer 1 or 2, e0 [m], v0 [m/s]."""
    lat, psi = abs(lat), abs(psi)
    if layer == 1:
        floor_half, capture = 0.5 * ch.floor_width, 0.5 * ch.mouth_width
        if length * math.sin(psi) + width * math.cos(psi) > ch.mouth_width:
            return 1.0, 'too wide across the mouth (heading error %.1f deg)' % math.degrees(psi)
    else:
        floor_half = capture = 0.5 * width
    if lat > capture:
        return 1.0, 'centre %.3f m off the axis (capture %.3f m)' % (lat, capture)
    e = lat + 0.5 * length * math.sin(psi) + 0.5 * width * math.cos(psi) - floor_half
    if e <= 0.0:
        return 0.0, 'clean entry'
    return 1.0 - math.exp(-(e / e0) ** 2 * max(v, 0.0) / v0), 'corner overhang %.3f m' % e


class BrickField:
    """All bricks and how they fall, land and settle.

    grid: the environment's broad phase (geometry.Grid) holding static boxes and the boxes of
    RESTING / ON_WALL bricks; channels: list of ChannelGeom; params: the ``bricks`` section of
    config/environment.yaml; rng: numpy Generator (the only randomness).
    """

    def __init__(self, inits, channels, grid, params, rng):
        self.bricks = [Brick(i) for i in inits]
        self.by_id = {b.id: b for b in self.bricks}
        if len(self.by_id) != len(self.bricks):
            raise ValueError('duplicate brick ids')
        self.channels = list(channels)
        self.grid = grid
        self.rng = rng
        self.g = float(params.get('gravity', 9.81))
        self.e0 = float(params['bounce_overhang_scale'])
        self.v0 = float(params['bounce_speed_scale'])
        self.out_speed = tuple(params['bounce_out_speed'])
        self.restitution = float(params['bounce_restitution'])
        self.heading_sigma = math.radians(float(params['bounce_heading_sigma_deg']))
        self.support_eps = float(params['support_tolerance'])
        self.falling = []
        for b in sorted(self.bricks, key=lambda b: b.box.cz):
            grid.insert(b.box)
        for b in self.bricks:                     # who rests on whom (stacked pillars)
            sup, item = self.support_under(b, b.box.zmin + self.support_eps, exclude=b)
            if item is not None and item.owner is not None and abs(sup - b.box.zmin) < 0.02:
                b.supported_by = item.owner

    # --- queries ---------------------------------------------------------------------------
    def support_under(self, b, below, exclude=None):
        """(top z [m], item or None) of the highest support under brick b's centre whose top is at
        most ``below`` [m]."""
        x, y = b.box.cx, b.box.cy
        best, item = 0.0, None
        for it in self.grid.at(x, y):
            o = it.owner
            if o is exclude or it.zmax > below or it.zmax <= best:
                continue
            if o is None:
                if it.kind == 'uav_wall_wing' or it.rolled or (b.bounced >= 0 and
                                                                it.kind == 'uav_wall_block'):
                    continue
            elif o.state != RESTING and o.state != ON_WALL:
                continue
            if it.contains_xy(x, y):
                best, item = it.zmax, it
        return best, item

    # --- transitions -----------------------------------------------------------------------
    def take(self, b, uav):
        """A UAV grasped b: out of the broad phase; what rested on it starts falling."""
        if b.state in (RESTING, ON_WALL):
            self.grid.remove(b.box)
        b.state, b.attached_to, b.last_uav, b.supported_by = ATTACHED, uav, uav, None
        b.version += 1
        if b in self.falling:
            self.falling.remove(b)
        for o in self.bricks:
            if o.supported_by is b and o.state == RESTING:
                self.grid.remove(o.box)
                o.supported_by = None
                self._start_fall(o, 0.0, 0.0, 0.0)

    def place_on_wall(self, brick_id, channel, layer, along):
        """Put a brick ON_WALL at ``along`` [m] from the start of channel index ``channel`` in
        ``layer`` (1, 2), as if it had settled there: a restarted trial keeps the bricks already
        placed (sim_world ``~wall_bricks``).  Place layer 1 before layer 2.  Raises ValueError on
        an unknown brick or channel, a brick not RESTING, or no free position within 0.05 m."""
        b = self.by_id.get(brick_id)
        ch = next((c for c in self.channels if c.index == int(channel)), None)
        if b is None or ch is None or int(layer) not in (1, 2):
            raise ValueError('wall brick %r: unknown brick, channel %r or layer %r'
                             % (brick_id, channel, layer))
        if b.state != RESTING:
            raise ValueError('wall brick %s: is %s, not RESTING' % (brick_id, b.state))
        layer = int(layer)
        slot = self._free_slot(ch, layer, float(along) - ch.half, b.length)
        if slot is None or abs(slot + ch.half - float(along)) > 0.05:
            raise ValueError('wall brick %s: no free position in channel %d layer %d at %.3f m'
                             % (brick_id, ch.index, layer, float(along)))
        self.take(b, '')
        below = [o for o in ch.layers[1] if abs(o.along - ch.half - slot) < 0.5 * o.length] \
            if layer == 2 else []
        x, y = ch.point(slot, 0.0)
        b.set_pose((x, y, ch.floor_z + (layer - 0.5) * b.height), ch.heading)
        b.state, b.attached_to, b.rot = ON_WALL, '', None
        b.channel, b.layer, b.along = ch.index, layer, slot + ch.half
        b.supported_by = below[0] if below else None
        ch.layers[layer].append(b)
        self.grid.insert(b.box)

    def release(self, b, vx, vy, vz):
        """The magnet let b go with velocity (vx, vy, vz) [m/s] of its centre."""
        b.attached_to, b.rot, b.bounced = '', None, -1
        self._start_fall(b, vx, vy, vz)

    def _start_fall(self, b, vx, vy, vz):
        b.state, b.vx, b.vy, b.vz = FALLING, vx, vy, vz
        b.version += 1
        if b not in self.falling:
            self.falling.append(b)

    # --- dynamics --------------------------------------------------------------------------
    def step(self, t, dt):
        """Advance the falling bricks by dt [s]; return the SimEvents at time t [s]."""
        if not self.falling:
            return []
        events = []
        for b in list(self.falling):
            box = b.box
            prev_bottom = box.zmin
            b.vz -= self.g * dt
            box.set_pose((box.cx + b.vx * dt, box.cy + b.vy * dt, box.cz + b.vz * dt), box.heading)
            b.version += 1
            if b.bounced < 0 and self._channel_capture(b, prev_bottom, t, events):
                continue
            sup, item = self.support_under(b, prev_bottom + self.support_eps, exclude=b)
            if box.zmin <= sup:
                self._land(b, sup, item, t, events)
        return events

    def _channel_capture(self, b, prev_bottom, t, events):
        box = b.box
        # the channels the brick lies along first, then the nearest axis: at a W joint (end_i =
        # start_i+1) a brick at the start of channel i+1 also lies within channel i's end
        # rectangle; in index order channel i took it and threw it off as 'too wide across the
        # mouth' (slot 0 of channels 1-3 bounced whenever its centre was on channel i's side of
        # the axis).  And a brick at the end of channel i, its centre a few cm toward channel
        # i+1, was judged in channel i+1 (perpendicular to it), whose slot-0 brick raised the
        # entry height there: a certain bounce (full trial seed 5, session 14: three times).
        # (The joint's inner corner, where the two blocks overlap, is not modelled further.)
        over = []                                  # (crossing it, |lat|, along, lat, channel)
        for ch in self.channels:
            along, lat = ch.local(box.cx, box.cy)
            if abs(along) <= ch.half and abs(lat) <= 0.5 * ch.mouth_width + b.half_across(ch.heading):
                over.append((line_angle(box.heading, ch.heading) > 0.25 * math.pi, abs(lat), along, lat, ch))
        if any(not o[0] for o in over):
            over = [o for o in over if not o[0]]   # (a channel it lies along: not the crossing one)
        for _, _, along, lat, ch in sorted(over, key=lambda o: o[:2]):
            below = [o for o in ch.layers[1] if abs(o.along - ch.half - along) < 0.5 * o.length]
            top2 = [o for o in ch.layers[2] if abs(o.along - ch.half - along) < 0.5 * o.length]
            layer = 3 if top2 else (2 if below else 1)
            floor = ch.floor_z + (layer - 1) * b.height
            entry = floor if below else ch.floor_z + ch.wing_height
            if box.zmin > entry or prev_bottom < floor - 0.05:
                continue                          # not yet there / already below (beside) it
            psi = line_angle(box.heading, ch.heading)
            v = math.sqrt(b.vz * b.vz + 2.0 * self.g * max(0.0, box.zmin - floor))
            if layer == 3:
                p, why = 1.0, 'landed on layer 2 (channels hold two layers)'
            else:
                p, why = bounce_probability(lat, psi, v, b.length, b.width, layer, ch, self.e0,
                                            self.v0)
            bounce = p >= 1.0 or (p > 0.0 and self.rng.random() < p)
            slot = None if bounce else self._free_slot(ch, layer, along, b.length)
            if slot is None and not bounce:
                bounce, why = True, 'no room in layer %d near %.2f m' % (layer, along + ch.half)
            text = ('lat %.3f m, heading err %.1f deg, impact %.2f m/s, p_bounce %.2f: %s'
                    % (lat, math.degrees(psi), v, p, why))
            if bounce:
                self._bounce(b, ch, lat, along)
                events.append(SimEvent(t, 'BRICK_BOUNCED', b.last_uav, b.id, float(ch.index),
                                       'channel %d: %s' % (ch.index, text)))
            else:
                h = ch.heading if abs(wrap(box.heading - ch.heading)) <= 0.5 * math.pi \
                    else wrap(ch.heading + math.pi)
                x, y = ch.point(slot, 0.0)
                b.set_pose((x, y, floor + 0.5 * b.height), h)
                b.state, b.vx, b.vy, b.vz = ON_WALL, 0.0, 0.0, 0.0
                b.channel, b.layer, b.along = ch.index, layer, slot + ch.half
                b.supported_by = below[0] if below else None
                ch.layers[layer].append(b)
                self.falling.remove(b)
                self.grid.insert(box)
                events.append(SimEvent(t, 'BRICK_ON_WALL', b.last_uav, b.id, float(ch.index),
                                       'channel %d layer %d along %.3f m; %s'
                                       % (ch.index, layer, b.along, text)))
            return True
        return False

    def _free_slot(self, ch, layer, along, length, gap=0.002):
        """Nearest free centre position (from the channel centre) [m] for a brick of length [m] in a
        layer, within length/2 + 0.05 m of ``along``; layer 2 also needs a layer-1 brick under the
        centre.  None if there is none."""
        lo, hi = -ch.half + 0.5 * length, ch.half - 0.5 * length
        if lo > hi:
            return None
        occ = [(o.along - ch.half - 0.5 * o.length, o.along - ch.half + 0.5 * o.length)
               for o in ch.layers[layer]]
        cands = [min(max(along, lo), hi)]
        for a, c in occ:
            cands += [a - 0.5 * length - gap, c + 0.5 * length + gap]
        sup = [(o.along - ch.half - 0.5 * o.length, o.along - ch.half + 0.5 * o.length)
               for o in ch.layers[1]] if layer == 2 else None
        best = None
        for s in cands:
            if s < lo - 1e-9 or s > hi + 1e-9 or abs(s - along) > 0.5 * length + 0.05:
                continue
            if any(s + 0.5 * length > a + 1e-9 and s - 0.5 * length < c - 1e-9 for a, c in occ):
                continue
            if sup is not None and not any(a <= s <= c for a, c in sup):
                continue
            if best is None or abs(s - along) < abs(best - along):
                best = s
        return best

    def _bounce(self, b, ch, lat, along):
        side = (1.0 if lat > 0.0 else -1.0) if lat != 0.0 else \
            (1.0 if self.rng.random() < 0.5 else -1.0)
        h = wrap(b.box.heading + self.rng.normal(0.0, self.heading_sigma))
        b.box.set_pose(b.box.center, h)
        out = 0.5 * ch.mouth_width + b.half_across(ch.heading) + 0.01
        x, y = ch.point(along, side * out)
        b.set_pose((x, y, b.box.cz), h)
        speed = self.rng.uniform(self.out_speed[0], self.out_speed[1])
        v_imp = math.sqrt(b.vz * b.vz + 2.0 * self.g * max(0.0, b.box.zmin - ch.floor_z))
        b.vx, b.vy = -ch.s * side * speed, ch.c * side * speed
        b.vz = self.restitution * v_imp
        b.bounced = ch.index

    def _land(self, b, sup, item, t, events):
        box = b.box
        box.set_pose((box.cx, box.cy, sup + 0.5 * b.height), box.heading)
        for _ in range(10):                        # push out of anything it overlaps
            moved = False
            for it in self.grid.query(box.xmin, box.xmax, box.ymin, box.ymax):
                o = it.owner
                if o is b or it.zmin >= box.zmax - 0.005 or it.zmax <= box.zmin + 0.005:
                    continue
                if o is not None and o.state not in (RESTING, ON_WALL):
                    continue
                mtv = footprint_mtv(box, it, 0.002)
                if mtv is not None:
                    box.set_pose((box.cx + mtv[0], box.cy + mtv[1], box.cz), box.heading)
                    moved = True
            if not moved:
                break
        sup2, item2 = self.support_under(b, box.zmin + self.support_eps, exclude=b)
        b.version += 1
        if sup2 < box.zmin - self.support_eps:     # pushed off its support: keep falling
            b.vx = b.vy = b.vz = 0.0
            return
        box.set_pose((box.cx, box.cy, sup2 + 0.5 * b.height), box.heading)
        b.state, b.vx, b.vy, b.vz = RESTING, 0.0, 0.0, 0.0
        b.supported_by = item2.owner if item2 is not None else None
        self.falling.remove(b)
        self.grid.insert(box)
        on = 'ground' if item2 is None else ('brick ' + item2.name if item2.owner else item2.name)
        after = ' after bouncing off channel %d' % b.bounced if b.bounced >= 0 else ''
        b.bounced = -1
        events.append(SimEvent(t, 'BRICK_LANDED', b.last_uav, b.id, box.zmin,
                               'on %s at (%.2f, %.2f, %.2f)%s'
                               % (on, box.cx, box.cy, box.cz, after)))
