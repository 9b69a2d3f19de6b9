"""Trial events about the UAVs: proximity, collisions, crashes, leaving the border (ROS-free).

World frame, SI units.  Every condition is latched with hysteresis so that one episode produces
one event:

* ``UAV_PROXIMITY``: the distance between two UAV origins drops below ``proximity_distance``;
  re-armed once it exceeds ``proximity_distance + proximity_hysteresis``.  uav/other: the pair
  (sorted by name), value: the distance [m].
* ``CRASH``: a contact point starts touching the ground, a wall box or a brick with a normal
  approach speed above ``crash_impact_speed`` (a 'prop' point at or above ``prop_strike_speed``,
  0 = any touch: a prop strike), or two
  UAVs' rotor discs touch (horizontal distance < 2 ``collision_radius`` and vertical
  < ``collision_height``).  A crash is final: ``crashed`` stays true.  value: impact speed [m/s].
* ``BORDER``: the UAV's origin leaves the border polygon; re-armed once it is back inside by
  ``border_hysteresis``.  value: distance outside [m] when detected.
"""
import math

from .geometry import convex_edges
from .types import SimEvent


def crash_reason(impacts, crash_speed, prop_speed):
    """(speed [m/s], text) of the first impact in ``impacts`` (contacts.WrenchResult.impacts) that
    crashes the UAV, or None."""
    for speed, kind, name, surf_kind in impacts:
        limit = prop_speed if kind == 'prop' else crash_speed
        if speed > limit or (kind == 'prop' and speed >= limit):
            what = 'prop strike' if kind == 'prop' else '%s impact' % kind
            return speed, '%s on %s (%s) at %.2f m/s (limit %.2f m/s)' % (what, name, surf_kind,
                                                                           speed, limit)
    return None


class EventMonitor:
    """Proximity / collision / border monitor for a fixed set of UAV names.

    border: (N, 2) convex polygon [m] (either orientation, or None: no border events);
    params: the ``events`` section of config/environment.yaml."""

    def __init__(self, names, border, params):
        self.names = list(names)
        self.prox = float(params['proximity_distance'])
        self.prox_h = float(params['proximity_hysteresis'])
        self.coll_r2 = (2.0 * float(params['collision_radius'])) ** 2
        self.coll_h = float(params['collision_height'])
        self.border_h = float(params['border_hysteresis'])
        self.edges = convex_edges(border) if border is not None and len(border) >= 3 else None
        self.pairs = [(a, b) for i, a in enumerate(sorted(self.names))
                      for b in sorted(self.names)[i + 1:]]
        self.near = {p: False for p in self.pairs}
        self.outside = {n: False for n in self.names}
        self._prox2 = self.prox * self.prox

    def border_depth(self, x, y):
        """Signed distance [m] inside the border (negative outside); inf without a border."""
        if self.edges is None:
            return math.inf
        best = math.inf
        for x0, y0, nx, ny in self.edges:
            d = (x - x0) * nx + (y - y0) * ny
            if d < best:
                best = d
        return best

    def step(self, t, pos, crashed):
        """Events at time t [s] from pos = {name: (x, y, z)} [m].

        Returns (events, collided) with collided = [(a, b, distance)] of UAV pairs that touched
        (the caller crashes both).  crashed: set of names already crashed (no new collisions)."""
        events, collided = [], []
        for pair in self.pairs:
            a, b = pair
            pa, pb = pos.get(a), pos.get(b)
            if pa is None or pb is None:
                continue
            dx, dy, dz = pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]
            h2 = dx * dx + dy * dy
            d2 = h2 + dz * dz
            if self.near[pair]:
                lim = self.prox + self.prox_h
                if d2 > lim * lim:
                    self.near[pair] = False
            elif d2 < self._prox2:
                self.near[pair] = True
                d = math.sqrt(d2)
                events.append(SimEvent(t, 'UAV_PROXIMITY', a, b, d,
                                       '%s and %s %.2f m apart (threshold %.2f m)'
                                       % (a, b, d, self.prox)))
            if (h2 < self.coll_r2 and abs(dz) < self.coll_h
                    and not (a in crashed and b in crashed)):
                collided.append((a, b, math.sqrt(d2)))
        if self.edges is not None:
            for n, p in pos.items():
                depth = self.border_depth(p[0], p[1])
                if self.outside.get(n):
                    if depth > self.border_h:
                        self.outside[n] = False
                elif depth < 0.0:
                    self.outside[n] = True
                    events.append(SimEvent(t, 'BORDER', n, '', -depth,
                                           '%s left the border polygon at (%.2f, %.2f)'
                                           % (n, p[0], p[1])))
        return events, collided
