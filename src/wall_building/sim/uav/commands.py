"""Command API of :class:`~.uav.UavSim` (the MRS UAV System services it stands in for).

Every command returns ``(success: bool, message: str)``.  Invalid input (NaN/inf, a reference
outside the safety area or the height limits, a bad trajectory, an unknown estimator or
constraint name, a command not allowed in the current state) returns ``(False, reason)`` and
changes nothing: the UAV keeps hovering / doing what it did.  References are in the ACTIVE
estimator's frame; headings [rad] CCW from +x, wrapped to [-pi, pi).
"""
import math

import numpy as np

from .attitude import wrap
from .estimators import BRICK, NAMES

_LANDED, _TAKING_OFF, _FLYING, _LANDING, _ELAND, _CRASHED = (
    'LANDED', 'TAKING_OFF', 'FLYING', 'LANDING', 'ELAND', 'CRASHED')


def _vec3(x):
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        return None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        return None
    return tuple(a.tolist())


def _angle(h):
    try:
        h = float(h)
    except (TypeError, ValueError):
        return None
    return wrap(h) if math.isfinite(h) else None


def _inside(poly, x, y):
    """Even-odd point-in-polygon test (points on an edge count as inside)."""
    inside = False
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        if (y1 > y) != (y2 > y):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if x < xc:
                inside = not inside
            elif x == xc:
                return True
    return inside


def _crosses(poly, ax, ay, bx, by):
    """True when segment a-b properly crosses an edge of the polygon."""
    def orient(px, py, qx, qy, rx, ry):
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)
    n = len(poly)
    for i in range(n):
        cx, cy = poly[i]
        dx, dy = poly[(i + 1) % n]
        o1 = orient(ax, ay, bx, by, cx, cy)
        o2 = orient(ax, ay, bx, by, dx, dy)
        o3 = orient(cx, cy, dx, dy, ax, ay)
        o4 = orient(cx, cy, dx, dy, bx, by)
        if o1 * o2 < 0.0 and o3 * o4 < 0.0:
            return True
    return False


class UavCommands:
    """Mixin: the commands of :class:`~.uav.UavSim` (uses its attributes)."""

    # ---------------------------------------------------------------- helpers
    def _deny(self, what, allowed):
        if self.state == _CRASHED:
            return False, f'{self.name}: {what}: rejected, the UAV crashed ({self.crash_reason})'
        if self.state not in allowed:
            return False, (f'{self.name}: {what}: not allowed in state {self.state} '
                           f'(allowed: {", ".join(allowed)})')
        return None

    def _check_point(self, what, p):
        """None if reference ``p`` (active frame) is allowed, else the reason."""
        s = self.safety
        lo, hi = ((s['min_height_brick'], s['max_height_brick']) if self.active == BRICK
                  else (s['min_height'], s['max_height']))
        if p[2] < lo:
            return (f'{what}: z {p[2]:.2f} m is below the minimum height {lo:.2f} m '
                    f'({self.active} frame)')
        if p[2] > hi:
            return f'{what}: z {p[2]:.2f} m is above the maximum height {hi:.2f} m ({self.active} frame)'
        if self.safety_area is not None:
            g = self._to_gps(p)
            if not _inside(self.safety_area, g[0], g[1]):
                return (f'{what}: ({p[0]:.2f}, {p[1]:.2f}) in the {self.active} frame = '
                        f'({g[0]:.2f}, {g[1]:.2f}) in the GPS frame is outside the safety area')
        return None

    def _check_path(self, what, a, b):
        if self.safety_area is None:
            return None
        ga, gb = self._to_gps(a), self._to_gps(b)
        if _crosses(self.safety_area, ga[0], ga[1], gb[0], gb[1]):
            return f'{what}: the straight path leaves the safety area'
        return None

    # ---------------------------------------------------------------- take-off / landing
    def takeoff(self):
        """Take off to ``landoff.takeoff_height`` above the surface the UAV stands on (LANDED only)."""
        d = self._deny('takeoff', (_LANDED,))
        if d:
            return d
        p, _, h = self.est.pose(self.active)
        z_goal = p[2] - self.gear_height + self.landoff['takeoff_height']
        hi = self.safety['max_height_brick' if self.active == BRICK else 'max_height']
        if z_goal > hi:
            return False, f'{self.name}: takeoff: take-off height {z_goal:.2f} m above the maximum {hi:.2f} m'
        self.home = tuple(self._to_gps(p))
        self.landing_home = False
        self.ctrl.reset()
        self.af.reset_rate_integral()
        self.trk.reset(p, h)
        self.trk.start_takeoff(z_goal)
        self.state = _TAKING_OFF
        self.armed = True
        self._t_takeoff = self._t
        return True, f'{self.name}: taking off to z {z_goal:.2f} m'

    def land(self):
        """Descend at the landing speed; on touch-down (mass-estimate collapse, or no vertical
        motion while the reference is below) the motors go off (``disarm_on_touchdown``)."""
        d = self._deny('land', (_FLYING,))
        if d:
            return d
        self.landing_home = False
        self._begin_landing(_LANDING)
        return True, f'{self.name}: landing'

    def land_home(self):
        """Fly to the take-off position at the current height, then land."""
        d = self._deny('land_home', (_FLYING,))
        if d:
            return d
        if self.home is None:
            return False, f'{self.name}: land_home: no take-off position known'
        z = self.trk.p[2]
        lo = self.safety['min_height_brick' if self.active == BRICK else 'min_height']
        z = max(z, lo)
        home = self._from_gps(self.home)
        goal = (home[0], home[1], z)
        why = self._check_point('land_home', goal)
        if why:
            return False, f'{self.name}: {why}'
        self.trk.set_goal(goal, self.trk.heading)
        self.landing_home = True
        return True, f'{self.name}: flying home ({goal[0]:.2f}, {goal[1]:.2f}) to land'

    def eland(self):
        """Emergency landing at the current place (faster descent)."""
        d = self._deny('eland', (_TAKING_OFF, _FLYING, _LANDING))
        if d:
            return d
        self.landing_home = False
        if self.state == _TAKING_OFF:
            self.trk.set_goal(self.trk.p, self.trk.heading)
        self._begin_landing(_ELAND)
        return True, f'{self.name}: emergency landing'

    # ---------------------------------------------------------------- references
    def hover(self):
        """Stop at the current position (the braking point under the active constraints)."""
        d = self._deny('hover', (_FLYING,))
        if d:
            return d
        self.landing_home = False
        self.trk.hover()
        return True, f'{self.name}: hovering'

    def goto(self, position, heading):
        """Fly to ``position`` (3,) [m] with ``heading`` [rad], both in the active estimator frame."""
        d = self._deny('goto', (_FLYING,))
        if d:
            return d
        p, h = _vec3(position), _angle(heading)
        if p is None:
            return False, f'{self.name}: goto: position {position!r} is not 3 finite numbers'
        if h is None:
            return False, f'{self.name}: goto: heading {heading!r} is not a finite number'
        why = self._check_point('goto', p) or self._check_path('goto', self.trk.p, p)
        if why:
            return False, f'{self.name}: {why}'
        self.landing_home = False
        self.trk.set_goal(p, h)
        return True, f'{self.name}: goto ({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}) heading {h:.2f}'

    def set_heading(self, heading):
        """Turn to ``heading`` [rad] keeping the position goal."""
        d = self._deny('set_heading', (_FLYING,))
        if d:
            return d
        h = _angle(heading)
        if h is None:
            return False, f'{self.name}: set_heading: heading {heading!r} is not a finite number'
        if self.trk.traj is not None:
            return False, f'{self.name}: set_heading: a trajectory is being followed'
        self.trk.set_heading(h)
        return True, f'{self.name}: heading {h:.2f}'

    def set_trajectory(self, dt, points):
        """Follow ``points`` = [(position (3,), heading), ...] sampled every ``dt`` [s] from now.

        Sample 0 is due at the acceptance time; the tracker follows under the active constraints
        and holds the last sample at the end."""
        d = self._deny('set_trajectory', (_FLYING,))
        if d:
            return d
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            return False, f'{self.name}: set_trajectory: dt {dt!r} is not a number'
        if not math.isfinite(dt) or dt <= 0.0:
            return False, f'{self.name}: set_trajectory: dt {dt!r} must be > 0'
        if dt > self.max_traj_dt:
            return False, f'{self.name}: set_trajectory: dt {dt} s above the maximum {self.max_traj_dt} s'
        try:
            n = len(points)
        except TypeError:
            return False, f'{self.name}: set_trajectory: points is not a list'
        if n == 0:
            return False, f'{self.name}: set_trajectory: empty trajectory'
        if n > self.max_traj_points:
            return False, (f'{self.name}: set_trajectory: {n} points, more than the maximum '
                           f'{self.max_traj_points}')
        xs, ys, zs, hs = [], [], [], []
        for k, item in enumerate(points):
            try:
                pos, hd = item
            except (TypeError, ValueError):
                pos, hd = None, None
            p, h = _vec3(pos), _angle(hd)
            if p is None or h is None:
                return False, (f'{self.name}: set_trajectory: point {k} {item!r} is not '
                               f'(finite position (3), finite heading)')
            why = self._check_point(f'set_trajectory: point {k}', p)
            if not why and k > 0:
                why = self._check_path(f'set_trajectory: segment {k - 1}-{k}', (xs[-1], ys[-1], zs[-1]), p)
            if why:
                return False, f'{self.name}: {why}'
            xs.append(p[0]); ys.append(p[1]); zs.append(p[2]); hs.append(h)
        why = self._check_path('set_trajectory: path to point 0', self.trk.p, (xs[0], ys[0], zs[0]))
        if why:
            return False, f'{self.name}: {why}'
        self.landing_home = False
        self.trk.set_trajectory(self._t, dt, xs, ys, zs, hs)
        return True, f'{self.name}: trajectory of {n} points, dt {dt} s ({(n - 1) * dt:.2f} s)'

    # ---------------------------------------------------------------- estimation / constraints
    def change_estimator(self, name):
        """Switch to estimator ``name`` (GPS, OPTFLOW or BRICK) without a lurch (BRICK only with a
        recent brick measurement)."""
        d = self._deny('change_estimator', (_LANDED, _TAKING_OFF, _FLYING, _LANDING, _ELAND))
        if d:
            return d
        if name not in NAMES:
            return False, (f'{self.name}: change_estimator: unknown estimator {name!r} '
                           f'(one of {", ".join(NAMES)})')
        if name == self.active:
            return True, f'{self.name}: change_estimator: {name} already active'
        if name == BRICK and not self.est.brick_healthy(self._t):
            age = self._t - self.est.brick_t
            return False, (f'{self.name}: change_estimator: BRICK has no recent measurement '
                           f'(last {age:.2f} s ago, timeout {self.est.brick_timeout:.2f} s)')
        old = self.active
        self._switch_estimator(name)
        return True, f'{self.name}: estimator {old} -> {name}'

    def set_constraints(self, name):
        """Activate the named constraint set of control.yaml (e.g. slow, medium, fast)."""
        d = self._deny('set_constraints', (_LANDED, _TAKING_OFF, _FLYING, _LANDING, _ELAND))
        if d:
            return d
        if name not in self.trk.sets:
            return False, (f'{self.name}: set_constraints: unknown set {name!r} '
                           f'(one of {", ".join(sorted(self.trk.sets))})')
        self.trk.set_constraints(name)
        self.active_constraints = name
        return True, f'{self.name}: constraints {name}'

    def feed_brick_measurement(self, t, position, heading):
        """Visual measurement of the UAV pose in a brick's frame (brick at the origin, its long
        axis = +x) taken at sim time ``t`` [s]: position (3,) [m], heading [rad].  It is taken to
        describe the pose at the time of the call (no latency model)."""
        if self.state == _CRASHED:
            return False, f'{self.name}: feed_brick_measurement: the UAV crashed'
        p, h = _vec3(position), _angle(heading)
        try:
            t = float(t)
        except (TypeError, ValueError):
            t = math.nan
        if p is None or h is None or not math.isfinite(t):
            return False, f'{self.name}: feed_brick_measurement: non-finite input'
        if t < self.est.brick_t:
            return False, f'{self.name}: feed_brick_measurement: stamp {t} older than the last one'
        af = self.af
        R = af.rotation()
        self.est.feed_brick(t, p[0], p[1], p[2], h, (af.px, af.py, af.pz, math.atan2(R[3], R[0])))
        return True, 'ok'
