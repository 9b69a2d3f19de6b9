"""Random arena generator: ``generate_arena(seed, **options) -> dict`` in the arena file format.

Seeded (numpy ``default_rng(seed)``), so a seed always gives the same arena.  Layout by rejection
sampling, in this order: the take-off area along a random border edge (its long side parallel to
the edge, ``takeoff_inset`` from the net), three UAV starts inside it, then the UAV wall 'W', the
UAV stack, the UGV stack and an 'L'-shaped two-segment UGV wall, each at a uniformly random
position and rotation, at least ``margin`` [m] inside the border and ``clearance`` [m] from
everything placed before.  Patterns: an independent random permutation of RRRRGGB per layer for
channels 0-2, OO for channel 3.  Coordinates are rounded to 0.1 mm and headings to 1 urad so the
returned dict is exactly what a saved file reloads to.
"""
import math

import numpy as np

from . import constants as K
from .geometry import ccw, direction, inside_depth, polygons_overlap, rect_corners
from .w_shape import canonical_w


class GenerationError(RuntimeError):
    """No valid layout was found within the attempt budget."""


def _rect(center, heading, length, width, pad=0.0):
    return rect_corners(center, heading, length + 2 * pad, width + 2 * pad)


def generate_arena(seed, border=None, size=K.ARENA_SIZE, margin=3.0, clearance=2.0,
                   takeoff_inset=1.0, max_attempts=400, max_restarts=20, verify=True, name=None):
    """A random valid arena as a YAML-ready dict.

    seed: int for numpy.random.default_rng.  border: convex polygon [[x, y], ...] [m]; default the
    rectangle (0, 0)-(size[0], size[1]).  margin [m]: structures' distance from the net.
    clearance [m]: minimum gap between distinct structures (and the take-off area).
    takeoff_inset [m]: take-off rectangle distance from its border edge.  max_attempts: samples
    per object before restarting the layout; max_restarts: layouts before giving up.
    verify: run loader.parse_arena on the result and raise GenerationError on any problem.
    Raises GenerationError when no layout fits (e.g. a border too small for the margins)."""
    rng = np.random.default_rng(seed)
    if border is None:
        border = [[0.0, 0.0], [size[0], 0.0], [size[0], size[1]], [0.0, size[1]]]
    poly = ccw(np.asarray(border, dtype=float))
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    for _ in range(max_restarts):
        layout = _try_layout(rng, poly, lo, hi, margin, clearance, takeoff_inset, max_attempts)
        if layout is not None:
            break
    else:
        raise GenerationError('seed %r: no arena layout found in %d restarts x %d attempts per '
                              'object (border too small for margin %.1f m / clearance %.1f m?)'
                              % (seed, max_restarts, max_attempts, margin, clearance))
    d = {'name': name or 'generated_%s' % seed, 'seed': seed, 'frame': 'world',
         'border': [[round(float(x), 4), round(float(y), 4)] for x, y in np.asarray(border, float)]}
    d.update(layout)
    d['pattern'] = {
        'layer%d' % (L + 1): [''.join(rng.permutation(list('RRRRGGB'))) for _ in range(3)] + ['OO']
        for L in range(K.N_LAYERS)}
    if verify:
        from .loader import parse_arena
        problems = parse_arena(d)[1]
        if problems:
            raise GenerationError('seed %r: generated an invalid arena:\n%s' % (seed, '\n'.join(problems)))
    return d


def _xy(p):
    return [round(float(p[0]), 4), round(float(p[1]), 4)]


def _h(a):
    return round(math.atan2(math.sin(a), math.cos(a)), 6)


def _try_layout(rng, poly, lo, hi, margin, clearance, inset, attempts):
    placed = []              # footprints (corner arrays) of placed objects

    def free(corners_list, need_margin):
        for c in corners_list:
            if float(np.min(inside_depth(poly, c))) < need_margin:
                return False
        for c in corners_list:
            for p in placed:
                if polygons_overlap(c, p):
                    return False
        return True

    # take-off area along a border edge
    edges = np.roll(poly, -1, axis=0) - poly
    lens = np.hypot(edges[:, 0], edges[:, 1])
    tl, tw = K.TAKEOFF_SIZE
    ok_edges = np.nonzero(lens >= tl + 2.0)[0]
    if len(ok_edges) == 0:
        return None
    takeoff = None
    for _ in range(attempts):
        i = int(rng.choice(ok_edges, p=lens[ok_edges] / lens[ok_edges].sum()))
        u = edges[i] / lens[i]
        n = np.array([-u[1], u[0]])                  # inward for a CCW polygon
        t = rng.uniform(0.5 * tl + 1.0, lens[i] - 0.5 * tl - 1.0)
        c = poly[i] + t * u + (inset + 0.5 * tw) * n
        h = math.atan2(u[1], u[0])
        corners = _rect(c, h, tl, tw)
        if float(np.min(inside_depth(poly, corners))) >= 0.0:
            takeoff = (c, h)
            break
    if takeoff is None:
        return None
    tc, th = takeoff
    placed.append(_rect(tc, th, tl, tw, clearance))
    u, v = direction(th), np.array([-math.sin(th), math.cos(th)])
    starts = []
    for base in (-6.0, 0.0, 6.0):
        a = base + rng.uniform(-1.5, 1.5)
        b = rng.uniform(-1.5, 1.5)
        p = tc + a * u + b * v
        starts.append([round(float(p[0]), 4), round(float(p[1]), 4), _h(rng.uniform(-math.pi, math.pi))])

    def sample(make):
        for _ in range(attempts):
            c = rng.uniform(lo, hi)
            h = rng.uniform(-math.pi, math.pi)
            item, corners = make(c, h)
            if free(corners, margin):
                for cr in corners:
                    placed.append(_grow(cr, clearance))
                return item
        return None

    def make_w(c, h):
        segs = canonical_w(c, h)
        segs = [type(s)(np.array(_xy(s.center)), _h(s.heading), s.length) for s in segs]
        return segs, [_rect(s.center, s.heading, s.length, K.FOOTPRINT_WIDTH) for s in segs]

    w = sample(make_w)
    if w is None:
        return None
    uav_stack = sample(lambda c, h: ((c, h), [_rect(c, h, *K.UAV_STACK_SIZE)]))
    if uav_stack is None:
        return None
    ugv_stack = sample(lambda c, h: ((c, h), [_rect(c, h, *K.UGV_STACK_SIZE)]))
    if ugv_stack is None:
        return None
    la, lb = float(rng.uniform(4.0, 6.0)), float(rng.uniform(3.0, 5.0))
    turn = math.pi / 2 if rng.random() < 0.5 else -math.pi / 2

    def make_ugv_wall(c, h):
        h2 = h + turn
        segs = [(c + 0.5 * la * direction(h), h, la), (c + 0.5 * lb * direction(h2), h2, lb)]
        return segs, [_rect(sc, sh, ln, K.UGV_WALL_WIDTH) for sc, sh, ln in segs]

    ugv_wall = sample(make_ugv_wall)
    if ugv_wall is None:
        return None
    return {
        'takeoff_area': {'center': _xy(tc), 'heading': _h(th), 'size': [tl, tw]},
        'uav_start': starts,
        'uav_wall': [{'center': _xy(s.center), 'heading': s.heading} for s in w],
        'ugv_wall': [{'center': _xy(sc), 'heading': _h(sh), 'length': round(ln, 4)}
                     for sc, sh, ln in ugv_wall],
        'uav_stack': {'center': _xy(uav_stack[0]), 'heading': _h(uav_stack[1])},
        'ugv_stack': {'center': _xy(ugv_stack[0]), 'heading': _h(ugv_stack[1])},
    }


def _grow(corners, pad):
    """Corners of a rectangle (CCW corner array) grown by pad [m] on every side."""
    c = corners.mean(axis=0)
    e1 = corners[1] - corners[0]
    e2 = corners[3] - corners[0]
    l1, l2 = float(np.hypot(*e1)), float(np.hypot(*e2))
    return rect_corners(c, math.atan2(e1[1], e1[0]), l1 + 2 * pad, l2 + 2 * pad)
