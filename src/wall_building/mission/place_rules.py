"""The placing's geometry and rules, ROS-free and side-effect free (mission/placing.py uses them):
where to look from, the robust spot, the descent's low-pass, the release check's viewpoint and
verdict, and FrameWatch (the GPS frame's motion during a placing, measured with the optic-flow
estimator)."""
import math

from .port import GPS, OPTFLOW


class FrameWatch:
    """The GPS frame's horizontal motion [m] since ``start()``, measured against the optic-flow
    estimator: m(t) = (gps(t) - of(t)) - (gps(t0) - of(t0)).  The GPS frame moves ~0.06 m/s in
    the sim (config/control.yaml gps: 0.7 m Gauss-Markov, tau 300 s, and the fused white noise),
    the optic-flow frame ~0.01 m/s (control.yaml optflow velocity bias), so the placing keeps its
    points (spots, the release position) in the GPS frame of ``start()`` (``to_placing``) and sends
    goals in the GPS frame of now (``to_gps``): the blind part of the descent and the release check
    ~4 s later then do not move with the GPS.  Without an optic-flow estimate (a UAV without one,
    a stale one, another estimator active) the last motion measured is held: the placing works in
    the drifting GPS frame (docs/mission.md "The placing frame")."""

    def __init__(self, port, max_age=0.5, smoothing=0.0):
        self.port, self.max_age, self.smoothing = port, max_age, smoothing
        self.ref, self.last, self.t = None, (0.0, 0.0), None
        self.active = GPS           # the frame the controller flies in (``use``)

    def _offset(self):
        od, of = self.port.odometry(), self.port.optflow_position()
        if od is None or of is None or od.frame != GPS or not abs(od.stamp - of[1]) <= self.max_age:
            return None
        e = (od.position[0] - of[0][0], od.position[1] - of[0][1])
        return e if all(math.isfinite(v) for v in e) else None      # a NaN estimate: held

    def start(self):
        self.ref, self.last, self.t = self._offset(), (0.0, 0.0), self.port.now()
        return self.ref is not None

    def motion(self):
        """(dx, dy) [m]: the GPS frame's motion since start (held when not measurable), low-passed
        with the time constant ``smoothing`` [s]: the GPS estimate's own noise (white fixes through
        the fusion filter) moves it by a few cm within tenths of a second, faster than the UAV can
        follow; a goal jumping with it only restarts the tracker."""
        e = self._offset()
        if e is None:
            return self.last
        if self.ref is None:
            self.ref = e
        m = (e[0] - self.ref[0], e[1] - self.ref[1])
        now = self.port.now()
        k = 1.0 if self.smoothing <= 0.0 or self.t is None else \
            min(1.0, max(0.0, now - self.t) / self.smoothing)
        self.t = now
        self.last = (self.last[0] + k * (m[0] - self.last[0]), self.last[1] + k * (m[1] - self.last[1]))
        return self.last

    def measured(self):
        """Whether the motion is measured now (a fresh optic-flow estimate beside the GPS one)."""
        return self._offset() is not None

    def to_placing(self, p):
        m = self.motion()
        return (p[0] - m[0], p[1] - m[1]) + tuple(p[2:])

    def to_gps(self, p):
        m = self.motion()
        return (p[0] + m[0], p[1] + m[1]) + tuple(p[2:])

    def use(self, frame):
        """The controller now flies in ``frame`` (GPS, or OPTFLOW after ``start()`` measured the
        offset: the optic-flow frame is the placing frame shifted by that offset)."""
        if frame == OPTFLOW and self.ref is None:
            raise ValueError('FrameWatch: no optic-flow offset measured')
        self.active = frame

    def to_active(self, p):
        """p of the placing frame in the frame the controller flies in now."""
        if self.active == OPTFLOW:
            return (p[0] - self.ref[0], p[1] - self.ref[1]) + tuple(p[2:])
        return self.to_gps(p)

    def from_active(self, p):
        """p of the frame the controller flies in now, in the placing frame."""
        if self.active == OPTFLOW:
            return (p[0] + self.ref[0], p[1] + self.ref[1]) + tuple(p[2:])
        return self.to_placing(p)


class SpeedWatch:
    """Horizontal speed [m/s] of a point series (the body in the placing frame: its optic-flow
    position, i.e. the true motion up to the optic flow's small bias) over ``window`` [s]: the
    brick leaves with the UAV's true velocity, which the GPS estimate's velocity misstates while the
    GPS frame moves (~0.1 m/s, ROS trial seed 31, session 7: let go at 'rest' moving 0.1 m/s
    across the channel, 0.11 m off, bounced)."""

    def __init__(self, window=0.3):
        self.window, self.points = window, []

    def add(self, t, xy):
        self.points.append((t, xy[0], xy[1]))
        while len(self.points) > 2 and t - self.points[1][0] >= self.window:
            self.points.pop(0)

    def speed(self):
        """The speed over the window, or None before it has filled."""
        if len(self.points) < 2 or self.points[-1][0] - self.points[0][0] < 0.5 * self.window:
            return None
        (t0, x0, y0), (t1, x1, y1) = self.points[0], self.points[-1]
        return math.hypot(x1 - x0, y1 - y0) / (t1 - t0)


def held_offset(position, heading):
    """(x, y) [m] of the carried brick's centre from the body origin, in the body frame, from the
    BRICK estimate when the magnet took it: the UAV ``position`` (x, y, z) and ``heading`` [rad] in
    the brick's frame (brick centre at the origin, port.py)."""
    c, s = math.cos(heading), math.sin(heading)
    return (-(c * position[0] + s * position[1]), -(-s * position[0] + c * position[1]))


def brick_shift(offset, heading):
    """(dx, dy) [m] from the body origin to the carried brick's centre in the frame where the body
    faces ``heading``: ``offset`` (held_offset, body frame) rotated by it; (0, 0) without one."""
    if offset is None:
        return (0.0, 0.0)
    c, s = math.cos(heading), math.sin(heading)
    return (c * offset[0] - s * offset[1], s * offset[0] + c * offset[1])


def nearer_peer(here, goal, peers, radius, clearance):
    """(name, point) of the move from ``here`` to ``goal`` (x, y, z) [m] among live, flying peers
    within ``clearance`` [m] vertically of the goal: ``(None, goal)`` when it comes nearer than
    ``radius`` [m] horizontally to none of them (or leads away from them); else the first such
    peer and the farthest point of the move that stays ``radius`` from every one (``here`` when
    the UAV already stands within ``radius`` of one and the move brings it closer).
    ALIGN's moves along the channel (the view point, the search) are no transfers, and a peer's leg
    near the channel can "lead away" from where this UAV was (ROS trial seed 31, session 6: the
    search along channel 1 met uav1's leg at the W joint: collision).  The move goes on to the
    edge instead of holding where it is: a peer on a level leg held R + H outside this UAV's claim
    backs away once this UAV's position comes within R + H/2 of it (team rule 5), and holding
    short of R from it would wait for a peer that waits for this UAV (full trial seed 1, session
    11: uav3's view point 0.9 m beyond its place toward uav1, which held its leg 3.3 m away; the
    alignment timed out after 30 s and the brick was let go beside the wall)."""
    from .coordination import leg_entry
    t_stop, who = 1.0, None
    for name in sorted(peers or {}):
        p = peers[name]
        if not p.alive or p.landed or p.position is None:
            continue
        q = p.position
        if abs(q[2] - goal[2]) >= clearance:
            continue
        dh = math.hypot(here[0] - q[0], here[1] - q[1])
        dg = math.hypot(goal[0] - q[0], goal[1] - q[1])
        if not (dg < radius and dg < dh - 0.05):
            continue
        # where the move enters the disc of radius R around q (0: it stands inside already)
        t = 0.0 if dh <= radius else (leg_entry(q, here, goal, radius) or 0.0)
        if who is None or t < t_stop:
            t_stop, who = t, name
    if who is None:
        return None, tuple(goal)
    return who, (here[0] + t_stop * (goal[0] - here[0]), here[1] + t_stop * (goal[1] - here[1]),
                 goal[2])


def view_point(spot, length, heading, channel_heading, pp):
    """(x, y) [m] from which the depth camera sees the place ``spot`` (x, y) of a brick of
    ``length`` [m] complete, facing ``heading``: the spot's left neighbour's end (or the channel's
    start), ``0.5 * length + spot_gap`` before the spot along the channel, ``view_row_end`` ahead
    of the body.  With a brick carried the wall under the body is unseen (the carried brick's and
    the leg's shadows: docs/mission.md "The view point")."""
    e = 0.5 * length + pp.spot_gap
    c = (spot[0] - e * math.cos(channel_heading), spot[1] - e * math.sin(channel_heading))
    return (c[0] - pp.view_row_end * math.cos(heading), c[1] - pp.view_row_end * math.sin(heading))


def on_axis(point, origin, heading, lateral):
    """(x, y) [m]: ``point`` moved across the line through ``origin`` along ``heading`` to
    ``lateral`` [m] left of it (its position along the line kept)."""
    n = (-math.sin(heading), math.cos(heading))
    d = lateral - along(heading + 0.5 * math.pi, point, origin)
    return (point[0] + d * n[0], point[1] + d * n[1])


class AxisWatch:
    """ALIGN's estimate of the channel's axis across it, from every place detection (complete or
    not: each lies on the wall strip the detector found): the offset [m] of the detected axis from
    the mapped channel line, low-passed with ``gain``.  The map is in the scan's GPS frame (up to
    ~1 m away since); the D435's 58 deg axis across the channel sees +-0.7 m at the alignment
    height, so a view point on the mapped line can leave the wall at the image's edge, where no
    spot is complete (ROS trial seed 31, session 7: 0.4 m off, only incomplete spots)."""

    def __init__(self, origin, heading, gain):
        self.origin, self.heading, self.gain = origin, heading, gain
        self.lateral, self.n = 0.0, 0

    def add(self, point):
        d = along(self.heading + 0.5 * math.pi, point, self.origin)
        self.lateral = d if self.n == 0 else self.lateral + self.gain * (d - self.lateral)
        self.n += 1
        return self.lateral

    def place(self, point):
        """point (x, y) moved onto the estimated axis."""
        return on_axis(point, self.origin, self.heading, self.lateral)


def median(values):
    """The median of a non-empty sequence of numbers (the mean of the middle two for an even count)."""
    v = sorted(values)
    n = len(v)
    return 0.5 * (v[(n - 1) // 2] + v[n // 2])


def robust_spot(spots, spread, min_spots):
    """The median (x, y) [m] of ``spots`` [(x, y)] and whether at least ``min_spots`` lie within
    ``spread`` of it (a stray spot, the free stretch's start misread, does not move it)."""
    if not spots:
        return None, False
    m = (median(p[0] for p in spots), median(p[1] for p in spots))
    near = sum(1 for p in spots if math.hypot(p[0] - m[0], p[1] - m[1]) <= spread)
    return m, near >= min_spots


def along(heading, point, origin):
    """Signed distance [m] of point from origin along heading."""
    return (point[0] - origin[0]) * math.cos(heading) + (point[1] - origin[1]) * math.sin(heading)


class DescendSpot:
    """DESCEND's place spot (x, y) [m] in the placing frame, from ALIGN's spot: across the channel
    (``heading``) the low-pass of the spots within ``lateral_gate`` of it (filter_spot; the
    incomplete ones too with ``lateral_any``); along it the median of the complete spots of the
    last ``window`` [s] that lie within ``spread`` of ALIGN's spot (at least ``min_spots`` of
    them, else it stays).  A low-pass gated around its own value walks with a run of spots too
    far that come within its gate one after the other: full trial seed 1, session 11, uav3 over
    the empty channel 2 at the W joint, 1.30-1.42 m above the layer, 3 in 10 complete spots
    +0.09 to +0.41 m too far along; the mean moved +0.07 m, the first brick landed 0.17 m off its
    slot and the whole row after it off the pattern.  Bound to ALIGN's median and taken as a
    median, the many right spots hold it.  (The along correction is for the placing frame's own
    drift, the optic flow's bias: a few cm between ALIGN and the release.)"""

    def __init__(self, spot, heading, lateral_gate, spread, window, min_spots, lateral_any=False):
        self.anchor, self.mean = tuple(spot[:2]), list(spot[:2])
        self.heading, self.lateral_gate, self.lateral_any = heading, lateral_gate, lateral_any
        self.spread, self.window, self.min_spots = spread, window, max(1, min_spots)
        self.recent = []                        # [(stamp, (x, y))] complete spots used along

    def add(self, stamp, p, complete, along_ok=True):
        """A spot p (x, y) of the placing frame seen at ``stamp`` [s]; ``along_ok`` False: not
        used along the channel (below spot_min_height).  Returns the spot."""
        self.mean = filter_spot(self.mean, p, complete, self.heading, self.lateral_gate,
                                lateral_any=self.lateral_any, along_ok=False)
        if not (complete and along_ok and
                math.hypot(p[0] - self.anchor[0], p[1] - self.anchor[1]) < self.spread):
            return tuple(self.mean)         # (the median of a window thinning out is only noise)
        self.recent.append((stamp, tuple(p[:2])))
        self.recent = [(t, q) for t, q in self.recent if stamp - t <= self.window]
        if len(self.recent) >= self.min_spots:
            m = median(along(self.heading, q, self.mean) for _, q in self.recent)
            self.mean = [self.mean[0] + m * math.cos(self.heading), self.mean[1] + m * math.sin(self.heading)]
        return tuple(self.mean)


def filter_spot(mean, position, complete, heading, lateral_gate, gain=0.3, lateral_any=False,
                along_ok=None):
    """The place spot's low-pass [m] (the spot is noisy frame to frame): across the channel
    (``heading``) from a complete detection within ``lateral_gate`` (any detection with
    ``lateral_any``: each lies on the channel's axis, but the ROS trial's incomplete ones lay
    0.06-0.07 m to one side, session 6), along it from a complete one (``along_ok``, default
    ``complete``: e.g. only one near the current mean)."""
    along_ok = complete if along_ok is None else along_ok
    d_al = along(heading, position, mean)
    d_lat = along(heading + 0.5 * math.pi, position, mean)
    k_al = gain if along_ok else 0.0
    k_lat = gain if (complete or lateral_any) and abs(d_lat) < lateral_gate else 0.0
    c, s = math.cos(heading), math.sin(heading)
    return [mean[0] + k_al * d_al * c - k_lat * d_lat * s, mean[1] + k_al * d_al * s + k_lat * d_lat * c]


def align_height(item, p):
    """Body z [m] (GPS frame) of the alignment over the channel: ``place.align_above_layer`` above
    the layer surface (place z is the brick centre), never above ``altitudes.place_height``."""
    return min(p.altitudes.place_height, item.place[2] - 0.1 + p.place.align_above_layer)


def check_viewpoint(rel_xy, length, channel_heading, pp):
    """(x, y) [m] of the release check: ``0.5 * length + check_back`` before where the brick was let
    go, along the channel.  Straight above it the shadow of the front leg next to the depth camera
    crosses the wall right under the body (the leg runs from beside the camera toward the body's
    centre): the placed brick was unseen and its slot read as free (vision_bench view with the
    UAV model: 4 of 6 frames).  From behind, the shadow falls on the neighbour (or before the
    channel's start) and the slot is in view."""
    d = 0.5 * length + pp.check_back
    return (rel_xy[0] - d * math.cos(channel_heading), rel_xy[1] - d * math.sin(channel_heading))


def check_height(surface, length, heading, channel_heading, pp):
    """Body z [m] (GPS frame) of the release check from ``check_viewpoint``, facing ``heading``:
    the depth camera (``check_camera_offset`` forward of the body) high enough above the layer
    surface that its view along the channel (``check_view_tan_*`` x its height) holds the neighbour's
    end before the slot (``check_view_behind``) and a RED spot after the brick
    (``check_view_ahead``); at least the alignment height (lower, the ROS place detections were
    mostly incomplete and jittered by +-0.1 m: trial seed 31, 1.25 m above the layer), at most
    ``altitudes.place_height`` (docs/mission.md "The release check")."""
    fwd = math.cos(heading - channel_heading) >= 0.0       # facing along the channel
    c = pp.check_camera_offset * (1.0 if fwd else -1.0)     # camera along the channel
    # the camera is tilted toward the body: its view reaches less far forward than backward
    t_ahead, t_behind = (pp.check_view_tan_forward, pp.check_view_tan_backward) if fwd else \
        (pp.check_view_tan_backward, pp.check_view_tan_forward)
    b = 0.5 * length + pp.check_back                        # body behind the brick's centre
    ahead = b + 0.5 * length + pp.check_view_ahead - c
    behind = 0.5 * length + pp.check_view_behind - b + c
    cam = max(ahead / t_ahead, behind / t_behind)
    z = max(surface + pp.check_camera_below + cam, surface + pp.align_above_layer)
    return z


def realign_reason(e_along, e_lat, pp):
    """Why the body, still off its spot at the release height after the settle timeout, should
    climb back and align again rather than let the brick go: 'across' when more than 2 x
    ``release_lateral_tolerance`` across the channel (the brick would bounce off), 'along' when
    more than ``release_along_realign`` along it (the brick lands on its neighbour or a slot on,
    and the rest of the row follows it), else None.  e_along, e_lat [m]: body - spot."""
    if abs(e_lat) > 2.0 * pp.release_lateral_tolerance:
        return 'across'
    if abs(e_along) > pp.release_along_realign:
        return 'along'
    return None


def check_verdict(votes, margin, dead_zone, min_bounced=1, length=0.0):
    """'placed', 'bounced' or 'unconfirmed' from the release check's votes [m] (where the free wall
    begins, from where the brick was let go, along the channel): the median beyond ``margin`` +-
    ``dead_zone``; within it (the GPS frame moved between the release and the check) or without
    votes: 'unconfirmed' (the brick is taken as placed).  'bounced' needs at least ``min_bounced``
    votes: one stray spot must not send the next brick onto a placed one; or two when every vote
    lies at least a quarter of the brick's ``length`` [m] behind the margin (half-way to where a
    bounced brick puts the free wall: full trial seed 3, a BLUE that bounced read -0.68 and -0.39 m
    in the 3 s of the check, was taken as placed, and the next brick went into its slot)."""
    if not votes:
        return 'unconfirmed'
    m = sorted(votes)[len(votes) // 2]
    if m > margin + dead_zone:
        return 'placed'
    if m < margin - dead_zone:
        if len(votes) >= min_bounced:
            return 'bounced'
        if len(votes) >= 2 and max(votes) < margin - max(dead_zone, 0.25 * length):
            return 'bounced'
    return 'unconfirmed'
