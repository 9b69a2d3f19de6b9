"""Zig-zag coverage path for scanning the arena (paper Sec. 5.1), ROS-free.

The path is made of straight lanes ("legs") joined by turns of radius rho = v_t^2 / a_max
(v_t = 1.5 m/s, a_max = 2 m/s^2: rho = 1.125 m).  A turn is the shortest same-direction
circle-line-circle connection between the end of one leg and the start of the next (a Dubins
LSL/RSR path); both turn circles' centres are kept inside the arena shrunk by
``safety_margin + rho``, so the whole path stays inside the arena shrunk by ``safety_margin``
(convexity).  Lanes are spaced by at most the swath width: the RealSense footprint across the
lanes at the top of the 1.7 m wall, seen from the 4.5 m scanning altitude with the 87 deg
horizontal FOV, minus the overlap.  The UAV keeps a constant heading during the whole scan
(``body_yaw`` from the lane direction: the D435's wide image axis lies along body x, so the UAV
flies the lanes sideways), so the footprint (87 deg across x 58 deg along the lanes) keeps its
orientation.

Speed profile: 3 m/s on the legs, v_t on the turns (lateral acceleration v^2/rho = a_max), and
accelerations/decelerations of at most a_max before and after the turns, from and to rest at the
ends.  ``ScanPlan.sample(dt)`` gives the time-parametrised trajectory (paper Eq. 1) for
control_manager/trajectory_reference.

Frame: world (x east, y north, z up) [m]; headings [rad] counter-clockwise from +x.  The planning
happens in a *sweep frame* rotated by the sweep heading (lanes along its +x axis).
"""
from dataclasses import dataclass, field, fields
import math
from typing import Optional

import numpy as np

from ..arena.geometry import ccw, inside_depth, polygon_area

_DEG_KEYS = {'fov_across_deg': 'fov_across', 'fov_along_deg': 'fov_along',
             'sweep_heading_deg': 'sweep_heading', 'body_yaw_deg': 'body_yaw'}


@dataclass(frozen=True)
class ScanParams:
    """Scan planning parameters (SI units; ``from_dict`` also takes ``*_deg`` keys in degrees).

    altitude [m] scanning altitude (paper 4.5); fov_across / fov_along [rad] RealSense depth FOV
    across / along the lanes (D435: 87 x 58 deg; paper "~90 deg"); overlap [-] fraction of the
    footprint width shared by adjacent lanes; coverage_height [m] plane on which the footprint
    is sized (the 1.7 m wall top: the smallest footprint of anything to be seen); safety_margin
    [m] minimum distance of the path from the net; coverage_inset [m] strip along the net that
    need not be seen at coverage_height (structures are >= 1 m inside the net); v_turn [m/s],
    a_max [m/s^2], v_scan [m/s] (paper 1.5, 2, 3); dt [s] trajectory sampling period (0.2);
    ds [m] internal path sampling step; sweep_heading [rad] lane direction, None = the best of
    the border's edge directions (shortest duration); body_yaw [rad] the UAV's heading relative
    to the lanes, held during the whole scan: the depth camera's wide axis (fov_across) must lie
    across the lanes (config/planning.yaml derives it from the mount, uav_frames.yaml)."""
    altitude: float = 4.5
    fov_across: float = math.radians(87.0)
    fov_along: float = math.radians(58.0)
    overlap: float = 0.2
    coverage_height: float = 1.7
    safety_margin: float = 2.0
    coverage_inset: float = 1.0
    v_turn: float = 1.5
    a_max: float = 2.0
    v_scan: float = 3.0
    dt: float = 0.2
    ds: float = 0.05
    sweep_heading: Optional[float] = None
    body_yaw: float = 0.0

    def __post_init__(self):
        def check(name, ok, what):
            if not ok:
                raise ValueError('scan parameter %s = %r: %s' % (name, getattr(self, name), what))
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name != 'sweep_heading' or v is not None:
                check(f.name, isinstance(v, (int, float)) and math.isfinite(v), 'must be a finite number')
        check('altitude', self.altitude > self.coverage_height, 'must be above coverage_height')
        check('coverage_height', self.coverage_height >= 0.0, 'must be >= 0 m')
        for n in ('fov_across', 'fov_along'):
            check(n, 0.0 < getattr(self, n) < math.radians(170.0), 'must be in (0, 170) deg')
        check('overlap', 0.0 <= self.overlap < 0.9, 'must be in [0, 0.9)')
        check('safety_margin', self.safety_margin >= 0.0, 'must be >= 0 m')
        check('coverage_inset', self.coverage_inset >= 0.0, 'must be >= 0 m')
        check('v_turn', self.v_turn > 0.0, 'must be > 0 m/s')
        check('a_max', self.a_max > 0.0, 'must be > 0 m/s^2')
        check('v_scan', self.v_scan >= self.v_turn, 'must be >= v_turn')
        check('dt', 0.0 < self.dt <= 5.0, 'must be in (0, 5] s')
        check('ds', 0.001 <= self.ds <= 0.5, 'must be in [0.001, 0.5] m')

    @classmethod
    def from_dict(cls, d):
        """Parameters from a dict (e.g. the ``scan`` section of config/planning.yaml); unknown keys
        raise ValueError."""
        kw, names = {}, {f.name for f in fields(cls)}
        for k, v in (d or {}).items():
            if k in _DEG_KEYS:
                kw[_DEG_KEYS[k]] = None if v is None else math.radians(float(v))
            elif k in names:
                kw[k] = None if v is None else float(v)
            else:
                raise ValueError('unknown scan parameter %r (known: %s)'
                                 % (k, ', '.join(sorted(names | set(_DEG_KEYS)))))
        return cls(**kw)

    @property
    def turn_radius(self):
        """rho = v_turn^2 / a_max [m] (paper Sec. 5.1)."""
        return self.v_turn ** 2 / self.a_max

    def footprint(self, z=None):
        """(along, across) extents [m] of the footprint on the plane at height z [m]
        (default coverage_height)."""
        h = self.altitude - (self.coverage_height if z is None else z)
        return 2.0 * h * math.tan(0.5 * self.fov_along), 2.0 * h * math.tan(0.5 * self.fov_across)

    @property
    def swath(self):
        """Maximum lane spacing [m]: footprint width at coverage_height times (1 - overlap)."""
        return self.footprint()[1] * (1.0 - self.overlap)


def _rot(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def shrink_convex(poly, d):
    """The convex polygon (N, 2) shrunk by d >= 0 [m] (points at least d inside every edge),
    counter-clockwise; an empty (0, 2) array when nothing is left."""
    p = ccw(np.asarray(poly, dtype=float))
    out = p.copy()
    for i in range(len(p)):
        a, e = p[i], p[(i + 1) % len(p)] - p[i]
        n = np.array([-e[1], e[0]]) / math.hypot(e[0], e[1])
        if len(out) == 0:
            break
        f = (out - a) @ n - d                   # >= 0 inside the moved half-plane
        res = []
        for j in range(len(out)):
            q, fq = out[j], f[j]
            r, fr = out[(j + 1) % len(out)], f[(j + 1) % len(out)]
            if fq >= 0.0:
                res.append(q)
            if (fq >= 0.0) != (fr >= 0.0):
                res.append(q + (r - q) * (fq / (fq - fr)))
        out = np.array(res).reshape(-1, 2)
    if len(out) < 3 or abs(polygon_area(out)) < 1e-9:
        return np.zeros((0, 2))
    return out


def _chord(poly, y):
    """(xmin, xmax) of the horizontal line at y inside a convex polygon, or None."""
    xs = []
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        if (y0 - y) * (y1 - y) <= 0.0 and y0 != y1:
            xs.append(x0 + (y - y0) * (x1 - x0) / (y1 - y0))
        elif y0 == y1 == y:
            xs += [x0, x1]
    return (min(xs), max(xs)) if xs else None


def _left(h):
    return np.array([-math.sin(h), math.cos(h)])


def _turn(a, ha, b, hb, sigma, rho):
    """Same-direction (sigma = +1 left / -1 right) arc-line-arc from (a, heading ha) to (b, hb)."""
    c1, c2 = a + sigma * rho * _left(ha), b + sigma * rho * _left(hb)
    dc = c2 - c1
    dist = math.hypot(dc[0], dc[1])
    out = []

    def arc(c, p, q):
        a0 = math.atan2(p[1] - c[1], p[0] - c[0])
        a1 = math.atan2(q[1] - c[1], q[0] - c[0])
        sweep = sigma * (math.fmod(sigma * (a1 - a0) + 4.0 * math.pi, 2.0 * math.pi))
        if abs(sweep) > 1e-9:
            out.append(('arc', c, rho, a0, sweep))
    if dist < 1e-9:
        out.append(('arc', c1, rho, math.atan2(a[1] - c1[1], a[0] - c1[0]), sigma * math.pi))
        return out
    u = dc / dist
    t1 = c1 - sigma * rho * _left(math.atan2(u[1], u[0]))
    t2 = t1 + dc
    arc(c1, a, t1)
    out.append(('line', t1, t2))
    arc(c2, t2, b)
    return out


def _prim_length(p):
    return float(np.hypot(*(p[2] - p[1]))) if p[0] == 'line' else abs(p[4]) * p[2]


def _transform(prims, R, reverse=False):
    out = []
    seq = prims[::-1] if reverse else prims
    for p in seq:
        if p[0] == 'line':
            a, b = R @ p[1], R @ p[2]
            out.append(('line', b, a) if reverse else ('line', a, b))
        else:
            off = math.atan2(R[1, 0], R[0, 0])
            a0, sw = p[3] + off, p[4]
            out.append(('arc', R @ p[1], p[2], a0 + sw, -sw) if reverse else
                       ('arc', R @ p[1], p[2], a0, sw))
    return out


def _zigzag(poly_s, params, first_dir):
    """Primitives in the sweep frame for a convex polygon poly_s (lanes along +x, ascending y)."""
    m, rho, s = params.safety_margin, params.turn_radius, params.swath
    pm, pc = shrink_convex(poly_s, m), shrink_convex(poly_s, m + rho)
    cov = shrink_convex(poly_s, params.coverage_inset)
    if len(pm) == 0 or len(pc) == 0 or len(cov) == 0:
        raise ValueError('arena too small for safety_margin %.2f m + turn radius %.2f m'
                         % (m, rho))
    eps = 1e-6
    ylo = max(cov[:, 1].min() + 0.5 * s, pc[:, 1].min() - rho + eps)
    yhi = min(cov[:, 1].max() - 0.5 * s, pc[:, 1].max() + rho - eps)
    if yhi <= ylo:
        lanes = [0.5 * (ylo + yhi)]
    else:
        n = 1 + int(math.ceil((yhi - ylo) / s - 1e-9))
        lanes = list(np.linspace(ylo, yhi, n))
        if (yhi - ylo) / (n - 1) < 2.0 * rho - 1e-9:
            raise ValueError('lane spacing %.2f m < 2 * turn radius %.2f m: reduce the overlap '
                             'or raise the altitude' % ((yhi - ylo) / (n - 1), 2.0 * rho))
    legs = []
    for k, y in enumerate(lanes):
        d = first_dir if k % 2 == 0 else -first_dir
        last, first = k == len(lanes) - 1, k == 0
        ce = _chord(pm, y) if last else _chord(pc, y + rho)
        cs = _chord(pm, y) if first else _chord(pc, y - rho)
        if ce is None or cs is None:
            raise ValueError('no room for lane %d at y = %.2f m of the sweep frame' % (k, y))
        xe = ce[1] if d > 0 else ce[0]
        xs = cs[0] if d > 0 else cs[1]
        if (xe - xs) * d < 0.0:
            xs = xe = 0.5 * (xs + xe)
        legs.append((np.array([xs, y]), np.array([xe, y]), 0.0 if d > 0 else math.pi, d))
    prims = []
    for k, (a, b, h, d) in enumerate(legs):
        if k > 0:
            pa, _, ph, pd = legs[k - 1][1], None, legs[k - 1][2], legs[k - 1][3]
            prims += _turn(pa, ph, a, h, 1.0 if pd > 0 else -1.0, rho)
        if np.hypot(*(b - a)) > 1e-9:
            prims.append(('line', a, b))
    return prims, lanes, cov, pm


def _sample(prims, ds, v_scan, a_lat):
    """Dense samples: points (N, 2), speed limit (N,) of the path's curvature."""
    pts, vlim = [], []
    prev = v_scan
    for p in prims:
        n = max(1, int(math.ceil(_prim_length(p) / ds)))
        u = np.arange(n) / n
        if p[0] == 'line':
            pts.append(p[1] + u[:, None] * (p[2] - p[1]))
            vl = np.full(n, v_scan)
        else:
            ang = p[3] + u * p[4]
            pts.append(p[1] + p[2] * np.stack([np.cos(ang), np.sin(ang)], axis=1))
            vl = np.full(n, min(v_scan, math.sqrt(a_lat * p[2])))
        vl[0] = min(vl[0], prev)            # a joint belongs to both primitives
        prev = vl[-1]
        vlim.append(vl)
    last = prims[-1]
    end = last[2] if last[0] == 'line' else last[1] + last[2] * np.array(
        [math.cos(last[3] + last[4]), math.sin(last[3] + last[4])])
    pts.append(end[None, :])
    vlim.append(np.array([0.0]))
    return np.concatenate(pts), np.concatenate(vlim)


def _profile(pts, vlim, a_max):
    """Arc length s, speed v and time t (N,) with |dv/dt| <= a_max, from and to rest."""
    d = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(d)])
    v = vlim.copy()
    v[0] = v[-1] = 0.0
    for i in range(len(d)):
        v[i + 1] = min(v[i + 1], math.sqrt(v[i] ** 2 + 2.0 * a_max * d[i]))
    for i in range(len(d) - 1, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * a_max * d[i]))
    vm = np.maximum(v[:-1] + v[1:], 1e-9)
    t = np.concatenate([[0.0], np.cumsum(2.0 * d / vm)])
    return s, v, t


@dataclass
class ScanPlan:
    """A planned scan.  primitives: world-frame ('line', p0, p1) / ('arc', centre, r, a0, sweep);
    points (N, 2), s, v, t (N,): dense path samples [m, m, m/s, s]; heading [rad] held constant;
    lanes: number of legs; lane_spacing [m]; regions (world, CCW): margin (the path's allowed
    area), coverage (what must be seen at coverage_height)."""
    params: ScanParams
    primitives: list
    points: np.ndarray
    s: np.ndarray
    v: np.ndarray
    t: np.ndarray
    heading: float
    lanes: int
    lane_spacing: float
    margin_polygon: np.ndarray
    coverage_polygon: np.ndarray
    extra: dict = field(default_factory=dict)

    @property
    def length(self):
        """Path length [m]."""
        return float(self.s[-1])

    @property
    def duration(self):
        """Flight time [s] along the path with the speed profile."""
        return float(self.t[-1])

    @property
    def lower_bound_length(self):
        """Coverage area / swath [m]: no lane-based path that sees the area can be shorter."""
        return abs(polygon_area(self.coverage_polygon)) / self.params.swath

    @property
    def lower_bound_duration(self):
        """lower_bound_length / v_scan [s]."""
        return self.lower_bound_length / self.params.v_scan

    def sample(self, dt=None):
        """Time-parametrised trajectory: times (M,) [s] every dt (default params.dt) up to the
        duration, positions (M, 3) [m] at the scanning altitude, headings (M,) [rad]."""
        dt = self.params.dt if dt is None else float(dt)
        if not dt > 0.0:
            raise ValueError('dt must be > 0 s, got %r' % dt)
        n = int(math.floor(self.duration / dt + 1e-9)) + 1
        tt = np.arange(n) * dt
        if tt[-1] < self.duration - 1e-9:
            tt = np.append(tt, self.duration)   # the end point, reached a little before dt
        ss = np.interp(tt, self.t, self.s)
        xyz = np.stack([np.interp(ss, self.s, self.points[:, 0]),
                        np.interp(ss, self.s, self.points[:, 1]),
                        np.full(len(tt), self.params.altitude)], axis=1)
        return tt, xyz, np.full(len(tt), self.body_heading)

    @property
    def body_heading(self):
        """The UAV's heading [rad] during the scan: the lane direction plus params.body_yaw."""
        return math.remainder(self.heading + self.params.body_yaw, 2.0 * math.pi)

    def summary(self):
        """Plain dict of the figures reported by plan_scan."""
        p = self.params
        along, across = p.footprint()
        return {'lanes': self.lanes, 'lane_spacing_m': self.lane_spacing,
                'sweep_heading_deg': math.degrees(self.heading),
                'body_heading_deg': math.degrees(self.body_heading), 'turn_radius_m': p.turn_radius,
                'footprint_at_coverage_height_m': [along, across], 'swath_m': p.swath,
                'length_m': self.length, 'duration_s': self.duration,
                'lower_bound_length_m': self.lower_bound_length,
                'lower_bound_duration_s': self.lower_bound_duration,
                'duration_ratio': self.duration / self.lower_bound_duration,
                'coverage_area_m2': abs(polygon_area(self.coverage_polygon)),
                'trajectory_points': int(math.floor(self.duration / p.dt + 1e-9)) + 2}


def _build(border, params, heading, first_dir, reverse):
    R = _rot(heading)
    poly_s = ccw(np.asarray(border, float) @ R)        # world -> sweep frame: R^T p
    prims_s, lanes, cov, pm = _zigzag(poly_s, params, first_dir)
    prims = _transform(prims_s, R, reverse)
    pts, vlim = _sample(prims, params.ds, params.v_scan, params.a_max)
    s, v, t = _profile(pts, vlim, params.a_max)
    spacing = float(lanes[1] - lanes[0]) if len(lanes) > 1 else 0.0
    return ScanPlan(params, prims, pts, s, v, t, float(heading), len(lanes), spacing,
                    ccw(pm @ R.T), ccw(cov @ R.T))


def plan_scan(border, params=None, start=None):
    """Plan the scan of the convex arena border (N, 2) [m].

    :param params: ScanParams (default: the paper's values)
    :param start: optional (x, y) [m] (e.g. UAV1's take-off position): the variant of the path
        (which corner, which direction) that starts closest to it is returned.
    :returns: ScanPlan.  Raises ValueError when the arena is too small for the margins."""
    params = params or ScanParams()
    poly = ccw(np.asarray(border, float))
    if params.sweep_heading is not None:
        headings = [params.sweep_heading]
    else:
        e = np.roll(poly, -1, axis=0) - poly
        headings = sorted({round(math.fmod(math.atan2(y, x) + 2 * math.pi, math.pi), 9)
                           for x, y in e if math.hypot(x, y) > 1e-6})
    best = None
    for h in headings:
        try:
            plan = _build(poly, params, h, 1.0, False)
        except ValueError as err:
            best = best or err
            continue
        if not isinstance(best, ScanPlan) or plan.duration < best.duration - 1e-6:
            best = plan
    if not isinstance(best, ScanPlan):
        raise best if best else ValueError('no sweep direction found')
    if start is None:
        return best
    variants = [best] + [_build(poly, params, best.heading, fd, rv)
                         for fd, rv in ((-1.0, False), (1.0, True), (-1.0, True))]
    start = np.asarray(start, float)[:2]
    return min(variants, key=lambda p: float(np.hypot(*(p.points[0] - start))))


def coverage(plan, polygon, z=None, resolution=0.2):
    """Fraction of the points of polygon (N, 2) [m] (a grid of the given resolution [m]) inside
    the union of the footprints on the plane at height z [m] (default coverage_height) along the
    dense path.  Returns (fraction, uncovered points (K, 2) world)."""
    along, across = plan.params.footprint(z)
    R = _rot(plan.heading)
    poly_s = ccw(np.asarray(polygon, float) @ R)
    pts = plan.points @ R
    x0, y0 = poly_s.min(axis=0)
    x1, y1 = poly_s.max(axis=0)
    xs = np.arange(x0, x1 + 1e-9, resolution)
    ys = np.arange(y0, y1 + 1e-9, resolution)
    gx, gy = np.meshgrid(xs, ys)
    grid = np.stack([gx.ravel(), gy.ravel()], axis=1)
    inside = (inside_depth(poly_s, grid) >= -1e-9).reshape(gx.shape)
    covered = np.zeros_like(inside)
    hx, hy = 0.5 * along, 0.5 * across
    for x, y in pts:
        i0, i1 = int(math.ceil((x - hx - x0) / resolution - 1e-9)), int(math.floor((x + hx - x0) / resolution + 1e-9))
        j0, j1 = int(math.ceil((y - hy - y0) / resolution - 1e-9)), int(math.floor((y + hy - y0) / resolution + 1e-9))
        if i1 >= 0 and j1 >= 0:
            covered[max(j0, 0):j1 + 1, max(i0, 0):i1 + 1] = True
    miss = inside & ~covered
    n_in = int(inside.sum())
    frac = 1.0 if n_in == 0 else 1.0 - int(miss.sum()) / n_in
    return frac, grid[miss.ravel()] @ R.T
